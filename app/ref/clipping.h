#pragma once
// Stage 3, clipping in homogeneous clip space, before the divide. GL's near and far planes
// (-w <= z <= w) are clipped exactly; x and y are clipped only against a guard band far outside
// the viewport (|x|, |y| <= guardBand * w), which keeps window coordinates inside the
// rasterizer's fixed-point range without changing which pixels a triangle covers. Varyings at
// a new vertex are interpolated linearly in clip space, which is perspective-correct.
// Does not model: user clip planes (gl_ClipDistance), depth clamping; x and y are not clipped to
// the viewport (the rasterizer's bounding box keeps to the target).
#include "ref/vertex_processing.h"

namespace shadelab::ref {

// A triangle clipped by six planes has at most 3 + 6 vertices.
inline constexpr int kMaxClippedVertices = 9;

template <typename T> struct ClippedPolygon {
    int count = 0;
    ClipVertex<T> vertices[kMaxClippedVertices];
};

// Whether the triangle lies inside every clip plane (the common case: no clipping needed).
template <typename T>
bool insideClipVolume(const ClipVertex<T>& a, const ClipVertex<T>& b, const ClipVertex<T>& c,
                      T guardBand);

// Sutherland-Hodgman against the six planes; count 0 when nothing is left. The polygon keeps
// the triangle's winding.
template <typename T>
ClippedPolygon<T> clipTriangle(const ClipVertex<T>& a, const ClipVertex<T>& b,
                               const ClipVertex<T>& c, int varyingCount, T guardBand);

} // namespace shadelab::ref
