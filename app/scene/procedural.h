#pragma once
// Meshes built from formulas rather than read from files: the test shapes of the committed
// assets (see app/tools/make_assets.cpp) and of unit tests.
//
// Every mesh is in model space, Y up, with indices three per triangle, counter-clockwise seen
// from outside (OpenGL's default front face), unit normals pointing outward, TEXCOORD_0 set
// and colors left empty. TEXCOORD_0 follows glTF: (0, 0) is the top-left of the image, so a
// texture reads upright and unmirrored seen from outside.
#include <array>

#include "scene/scene.h"

namespace shadelab::procedural {

// A sphere centred on the origin: `segments` slices around Y (longitude, u), `rings` bands
// from the north pole (+Y, v = 0) to the south pole (v = 1). The seam vertices are duplicated
// so u runs 0..1; each pole is one vertex per slice, so the pole bands are fans of proper
// triangles. segments >= 3, rings >= 2.
// Vertices: (rings - 1) * (segments + 1) + 2 * segments; triangles: 2 * segments * (rings - 1).
Mesh uvSphere(int segments, int rings, float radius = 1.0f);

// An axis-aligned cube centred on the origin: 24 vertices (4 per face, so each face has its
// own normal and its own 0..1 texture square), 12 triangles.
Mesh cube(float halfExtent = 1.0f);

// A ring torus around the Y axis, centred on the origin: `majorSegments` around Y (u),
// `minorSegments` around the tube (v). Seams duplicated.
// Vertices: (majorSegments + 1) * (minorSegments + 1); triangles: 2 * major * minor.
// majorSegments >= 3, minorSegments >= 3, 0 < minorRadius < majorRadius.
Mesh torus(int majorSegments, int minorSegments, float majorRadius, float minorRadius);

// A square in the XZ plane (y = 0) facing +Y, from -halfExtent to +halfExtent on X and Z,
// split into subdivisions x subdivisions quads. u runs 0..1 along +X, v 0..1 along +Z.
// Vertices: (subdivisions + 1)^2; triangles: 2 * subdivisions^2. subdivisions >= 1.
Mesh plane(int subdivisions, float halfExtent);

// The Utah teapot: Newell's 32 bicubic Bezier patches, each evaluated on a tessellation x
// tessellation grid of quads ((tessellation + 1)^2 vertices per patch, patch seams not
// welded), turned from the data's Z up to Y up; it stands on y = 0, 3.15 high, x from -3
// (handle) to about 3.43 (spout tip), z from -2 to 2. The vertices come patch by patch in the
// data set's order (rim 0-3, body 4-11, handle 12-15, spout 16-19, lid knob 20-23, lid 24-27,
// bottom 28-31), each patch row by row in u. Normals come from the patch derivatives;
// TEXCOORD_0 is the patch's (u, v). Triangles that would have zero area, where a patch edge
// collapses to a point (lid knob, bottom centre), are left out.
// Vertices: 32 (tessellation + 1)^2; triangles: 64 tessellation^2 - 8 tessellation.
// tessellation >= 2 (at 1 the corners of the spout tip patches fall on one line).
Mesh teapot(int tessellation);

// The teapot's patches as teapot() evaluates them, for the exact renderer (app/exact/): the
// 16 control points of patch `index` (0 .. teapotPatchCount() - 1, the data set's order) in
// teapot()'s Y-up model space; point 4 i + j is row i (along u) and column j (along v).
int teapotPatchCount();
std::array<dvec3, 16> teapotPatch(int index);

// A bicubic Bezier patch P(u, v) = sum B_i(u) B_j(v) control[4 i + j] and its derivatives.
struct BezierPatchPoint {
    dvec3 position, dPdu, dPdv;
};
BezierPatchPoint evaluateBezierPatch(const std::array<dvec3, 16>& control, double u, double v);
// The unit normal teapot() gives its vertices: dP/dv x dP/du (outward on every teapot patch),
// taken a little way towards the patch centre where an edge collapses to a point.
dvec3 bezierPatchNormal(const std::array<dvec3, 16>& control, double u, double v);

// The plane's texture: 8 x 8 squares over 256 x 256 pixels, so each square is 32 pixels and
// the edges fall on pixel boundaries at every mipmap level down to 8 x 8. The top-left square
// is light.
Image checkerboard();

} // namespace shadelab::procedural
