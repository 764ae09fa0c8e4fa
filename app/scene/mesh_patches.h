#pragma once
// A mesh as a file gives it, without a builder's layout (scene/grid_chart.h), seen as patches
// for `--mode auto`'s fewer triangles (docs/auto.md "Fewer triangles: meshes from files"):
// connected pieces of its triangles grown across shared vertex indices, each simplified by
// meshoptimizer with its border locked, at a few levels. No vertex is moved or made up: a
// level's triangles use the mesh's own vertices.
//
// Any mix of patches drawn simplified and as they are is watertight: every level of a patch has
// the patch's own border (its boundary chain, checked; a level that changes it is not kept), so
// where two patches meet they share the same edges at every level. Attribute seams and
// creases (vertices split by normal or texture coordinate) are borders between patches, since
// patches grow only across shared vertex indices; they stay as they are.
#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <vector>

#include "scene/scene.h"

namespace shadelab {

// The most triangles a patch grows to, and the largest angle between the face normal of a
// patch's first triangle and any other of its faces: small and flat enough to lie over a plane.
inline constexpr std::size_t kPatchTriangles = 256;
inline constexpr double kPatchFaceCosine = 0.5; // 60 degrees

// A level's largest geometric error, meshoptimizer's measure, as a share of the patch's extent
// (its bounding box's longest side): the bound (choice/patch_bound.h) then says which level a
// view allows, if any.
inline constexpr float kPatchLevelErrors[] = {0.0005f, 0.001f, 0.002f};
inline constexpr std::size_t kPatchLevelCount = std::size(kPatchLevelErrors);

// The largest angle of a level's faces from the patch's mean face: 78 degrees (the bound sees
// each drawing over the patch's plane, choice/patch_data.h).
inline constexpr double kLevelFaceCosine = 0.2;

struct MeshPatch {
    std::vector<std::uint32_t> triangles; // the mesh's triangles (index / 3) in the patch
    // Per level: the simplified patch's vertex indices (three a triangle, the mesh's vertices);
    // empty where the level was not kept: no fewer than 2/3 of the triangles of the level
    // before it, its border not the patch's, an edge used twice the same way, or a face more
    // than 78 degrees from the patch's mean face.
    std::array<std::vector<std::uint32_t>, kPatchLevelCount> levels;
};

// Every triangle of the mesh in one patch. A triangle with a repeated vertex or no area is a
// patch of its own with no level.
std::vector<MeshPatch> meshPatches(const Mesh& mesh);

// The patch's triangles as the mesh's vertex indices, three a triangle.
std::vector<std::uint32_t> patchIndices(const Mesh& mesh, const MeshPatch& patch);

// The mean face of the triangles of `indices` (their faces' normals weighted by area), not
// unit: a patch's axis.
dvec3 meanFace(const Mesh& mesh, const std::vector<std::uint32_t>& indices);

// A directed edge of a boundary chain: from, to.
using DirectedEdge = std::array<std::uint32_t, 2>;

// The boundary of a set of triangles as a chain: each edge used more often one way than the
// other, in that direction, sorted; `ok` is false where an edge's uses differ by more than one
// (no surface has such a border).
struct BoundaryChain {
    std::vector<DirectedEdge> edges;
    bool ok = true;
};
BoundaryChain boundaryChain(const std::vector<std::uint32_t>& indices);

// The mesh with each patch drawn at its level (`levelOf[p]`: 0 as it is, k its level k - 1; a
// level not kept is drawn as it is), with only the vertices it uses.
Mesh patchedMesh(const Mesh& mesh, const std::vector<MeshPatch>& patches,
                 const std::vector<std::uint8_t>& levelOf);

} // namespace shadelab
