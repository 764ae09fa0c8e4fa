#pragma once
// What the fewer-triangles bound of a mesh from a file (choice/patch_bound.h) needs of it
// whatever the view, computed once per mesh and kept: its patches and their levels
// (scene/mesh_patches.h), and per patch the plane it lies over, how far each level lies from it
// and how far the normals differ there, how fast the normals turn, and how near another sheet of
// the mesh comes.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "choice/normal_angles.h"
#include "scene/mesh_patches.h"

namespace shadelab::choice {

// A level of a patch against the patch, both seen over the patch's plane (model space).
struct PatchLevelGap {
    bool valid = false;     // every face of the level towards the axis, its normals' blends long
    double phi0 = kNoBound; // the unit normals' largest angle at the same point of the plane
    double gap = kNoBound;  // the surfaces' largest distance at the same point (along the axis)
    double tilt = kNoBound; // the level's faces' largest angle from the axis
};

struct PatchGeometry {
    dvec3 axis{0.0};        // the plane's normal: the patch's area-weighted face normal
    bool overPlane = false; // every face within 78 degrees of the axis, the border one simple loop
    double tilt = kNoBound; // its faces' largest angle from the axis
    double turn = kNoBound; // the normals' largest turn rate per unit length, patch and ring
    double ringWidth = 0.0; // how far past the patch's border its ring reaches, at least
    double longestEdge = 0.0;  // of its triangles
    bool crowded = false;      // many patches meet at it or near it: kept as it is
    bool drawsNothing = false; // every triangle on a line: no sheet, no neighbour, no crowd
    // How near a patch more than two steps away comes (a lower bound): another sheet of the mesh.
    double otherSheet = kNoBound;
    std::uint32_t centre = 0;            // the vertex nearest the patch's middle
    std::vector<std::uint32_t> vertices; // the mesh's vertices in the patch
    std::vector<std::uint32_t> ring;     // the triangles outside it with a vertex in it
    std::array<PatchLevelGap, kPatchLevelCount> levels;
};

struct PatchData {
    std::vector<MeshPatch> patches;
    std::vector<PatchGeometry> geometry; // per patch
    std::size_t vertices = 0, indices = 0;
};

// Computed once per mesh and kept for the next prediction, like chartData (choice/chart_data.h):
// the last few meshes, by their contents.
std::shared_ptr<const PatchData> patchData(const Mesh& mesh);

} // namespace shadelab::choice
