#pragma once
// The normals the lecture's three modes need, computed on the CPU only when a scene asks for
// them: averaged vertex normals (Gouraud and Phong on a curved surface) and face normals (flat
// shading, the lecture's cube).
#include <vector>

#include "scene/scene.h"

namespace shadelab {

// --normals: where the vertex normals of Gouraud and Phong come from.
enum class NormalSource {
    File,     // the file's NORMAL; where a mesh has none, face normals (glTF 2.0, 3.7.2.1)
    Averaged, // angle-weighted average of the faces around each position (see averagedNormals)
    Face,     // each triangle's own normal: faceted, like the lecture's cube
};

// normalize(cross(b - a, c - a)) in double, so counter-clockwise triangles face their normal;
// zero for a zero-area triangle (it covers no pixel, so its normal is never used).
vec3 faceNormal(const vec3& a, const vec3& b, const vec3& c);

// Per vertex, the number of its position among the distinct positions (bit-equal, -0 = +0), in
// order of first appearance: vertices split at texture seams or hard edges get one number.
// `weldedCount` (if given) receives how many distinct positions there are.
std::vector<std::uint32_t> weldPositions(const std::vector<vec3>& positions,
                                         std::size_t* weldedCount = nullptr);

// Per vertex: the sum of the normals of the triangles that meet at the vertex's *position*
// (vertices split at texture seams are welded), each weighted by the triangle's angle at that
// corner, normalised. Angle weighting (Thuermer and Wuethrich 1998) does not depend on how a
// face happens to be split into triangles, as area weighting does.
std::vector<vec3> averagedNormals(const Mesh& mesh);

// A copy in which every triangle has its own three vertices (indices 0, 1, 2, 3, ...), so a
// per-triangle value can ride on per-vertex attributes. Normals are dropped.
Mesh unshareVertices(const Mesh& mesh);

// For a mesh from unshareVertices: per vertex, the model-space centroid and face normal of
// its triangle (the inputs of flat shading).
struct FaceAttributes {
    std::vector<vec3> centroids;
    std::vector<vec3> normals;
};
FaceAttributes faceAttributes(const Mesh& unshared);

// The mesh with vertex normals from `source` (unshared when the normals are per face).
Mesh withNormals(const Mesh& mesh, NormalSource source);

} // namespace shadelab
