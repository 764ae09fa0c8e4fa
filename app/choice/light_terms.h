#pragma once
// The last step of the fewer-triangles bounds (choice/simplified_bound.h for a procedural
// mesh's blocks, choice/patch_bound.h for a file's patches): from how far the ray's two hits
// lie apart and how far the normals there differ, how far each light's terms of Phong can move.
#include "choice/normal_angles.h"
#include "shading/frame.h"

namespace shadelab::choice {

// How far apart the ray's two hits are (eye space) and how far the normals at them differ.
struct RayReach {
    double phi = kNoBound, run = kNoBound;
};

// The piece of surface around a vertex of it, eye space: where it is, its normal, and how far
// its vertices lie and their normals turn from them.
struct SurfaceSpan {
    dvec3 centre{0.0}, normal{0.0};
    double radius = 0.0, spread = 0.0;
};

// Every light's terms summed, in units of the light's colour times the texel (times 255 x the
// largest texel: steps): diffuse by phi + dL where N.L can be positive, specular by
// a tHigh^(a - 1) (2 phi + dL + dV), and the specular guard's step where N.L changes sign over
// the piece. kNoBound for a spot light or a shininess below 1.
double lightsBound(const Frame& frame, const SurfaceSpan& span, const RayReach& reach);

} // namespace shadelab::choice
