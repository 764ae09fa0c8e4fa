#pragma once
// Adaptive subdivision without cracks, for `--mode auto`'s Gouraud candidates (docs/auto.md).
//
// Each triangle asks for a level (1 = as it is); an edge is cut into the largest level of the
// triangles that share it (found by position, so vertices split at a seam still agree), and a
// triangle is cut into a grid of its own largest edge level, its grid points on an edge moved
// onto that edge's cuts. Two triangles that share an edge therefore put the very same vertices
// on it (computed from the edge's ends in one order, so bit for bit): no T-junction, no crack.
// New positions lie in their triangle's plane, so the silhouette does not change.
//
// The attributes of a new vertex are what the lecture's Phong shading interpolates there: the
// barycentric blend of the corners' values, and for the normal the blend of the corners'
// *normalised eye-space* normals, not renormalised (phong.vert normalises per vertex,
// phong.frag interpolates without renormalising). Written back to model space through the
// inverse of the instance's normal matrix, so that the vertex shader's `uNMatrix * normal`
// (without normalize: ShaderVariant::normalsAsGiven) gives Phong's interpolated normal.
#include <cstdint>
#include <span>
#include <vector>

#include "scene/scene.h"

namespace shadelab {

struct Subdivided {
    Mesh mesh;                                 // normals as Phong interpolates them (see above)
    std::vector<std::uint32_t> parentTriangle; // per new triangle, the triangle it came from
};

// `mesh` must have a normal per vertex (withNormals). `levels`: one per triangle, >= 1 (at
// most kMaxSubdivisionLevel). `eyeNormalFromModel`: the instance's uNMatrix in the frame it is
// drawn in. `textured`: its material samples a texture, so a texture seam is a crease (an edge
// whose two sides give its ends different normals, colours or, if textured, texture
// coordinates), which is not cut: a cut point lies on an edge only to float rounding, and a
// pixel centre on a crease that changed sides would change colour. `facing` (optional): per
// triangle, how it faces the eye in the frame it will be drawn in (1 front, 0 back, 2 edge-on
// or crossing the eye plane); an edge whose triangles face differently is a contour and is not
// cut either: a pixel centre on it that changed sides would show what lies behind the surface.
// Throws Error when the result would exceed kMaxSubdividedTriangles.
Subdivided subdivide(const Mesh& mesh, std::span<const int> levels, const dmat3& eyeNormalFromModel,
                     bool textured, std::span<const char> facing = {});

// Whether the mesh's material samples a texture (subdivide's `textured`).
bool samplesTexture(const Scene& scene, const Mesh& mesh);

// The levels' limits: 64 cuts an edge (4,096 triangles from one), 16 million triangles in all.
inline constexpr int kMaxSubdivisionLevel = 64;
inline constexpr std::size_t kMaxSubdividedTriangles = std::size_t{1} << 24;

} // namespace shadelab
