// A mesh from a file seen as patches (scene/mesh_patches.h): every triangle in one patch, each
// level of a patch with the patch's own border, and any mix of levels drawn without a crack
// from the mesh's own vertices.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "scene/mesh_patches.h"
#include "scene/procedural.h"
#include "support/mesh_edges.h"

namespace shadelab {
namespace {

// A procedural mesh as a file gives it: no layout.
Mesh asFromAFile(Mesh mesh) {
    mesh.grid.reset();
    return mesh;
}

TEST(MeshPatches, EveryTriangleIsInOnePatchAndEveryLevelHasThePatchsBorder) {
    for (const Mesh& mesh :
         {asFromAFile(procedural::torus(256, 128, 1.0f, 0.35f)),
          asFromAFile(procedural::uvSphere(192, 96)), asFromAFile(procedural::teapot(24))}) {
        const std::vector<MeshPatch> patches = meshPatches(mesh);
        std::vector<int> seen(mesh.triangleCount(), 0);
        std::size_t levels = 0;
        for (const MeshPatch& patch : patches) {
            EXPECT_LE(patch.triangles.size(), kPatchTriangles) << mesh.name;
            for (const std::uint32_t t : patch.triangles)
                ++seen[t];
            const BoundaryChain border = boundaryChain(patchIndices(mesh, patch));
            std::size_t before = patch.triangles.size();
            for (const std::vector<std::uint32_t>& level : patch.levels) {
                if (level.empty()) continue;
                ++levels;
                EXPECT_EQ(boundaryChain(level).edges, border.edges) << mesh.name;
                EXPECT_LE(3 * (level.size() / 3), 2 * before) << mesh.name;
                before = level.size() / 3;
            }
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1),
                  static_cast<std::ptrdiff_t>(mesh.triangleCount()))
            << mesh.name;
        EXPECT_GT(levels, patches.size() / 2) << mesh.name << ": most patches simplify";
    }
}

// Any mix of levels (a seeded draw per patch) is watertight: on the closed torus no edge, named
// by its positions, is used an odd number of times (a hole's border, a T-junction), and fewer
// triangles are drawn. The negative control: one triangle taken out of a level is a crack.
TEST(MeshPatches, AnyMixOfLevelsIsWatertightAndATriangleTakenOutIsACrack) {
    const Mesh mesh = asFromAFile(procedural::torus(256, 128, 1.0f, 0.35f));
    ASSERT_EQ(holesOf(mesh), 0) << "the torus is closed";
    std::vector<MeshPatch> patches = meshPatches(mesh);
    ASSERT_EQ(holesOf(patchedMesh(mesh, patches, {})), 0);
    std::mt19937 random(40);
    for (int trial = 0; trial < 4; ++trial) {
        std::vector<std::uint8_t> levelOf;
        for (std::size_t p = 0; p < patches.size(); ++p)
            levelOf.push_back(static_cast<std::uint8_t>(random() % (kPatchLevelCount + 1)));
        const Mesh drawn = patchedMesh(mesh, patches, levelOf);
        EXPECT_EQ(holesOf(drawn), 0) << "trial " << trial;
        EXPECT_LT(drawn.triangleCount(), mesh.triangleCount()) << "trial " << trial;
        EXPECT_LE(drawn.positions.size(), mesh.positions.size());
    }
    const Mesh all = patchedMesh(mesh, patches, {});
    EXPECT_EQ(all.triangleCount(), mesh.triangleCount()) << "level 0 everywhere: as it is";
    for (MeshPatch& patch : patches)
        if (!patch.levels[0].empty()) {
            patch.levels[0].resize(patch.levels[0].size() - 3);
            break;
        }
    const Mesh cracked = patchedMesh(mesh, patches, std::vector<std::uint8_t>(patches.size(), 1));
    EXPECT_GT(holesOf(cracked), 0);
}

TEST(MeshPatches, ABorderChainCountsEachEdgeByTheWayItIsUsed) {
    EXPECT_EQ(boundaryChain({0, 1, 2}).edges, (std::vector<DirectedEdge>{{0, 1}, {1, 2}, {2, 0}}));
    const BoundaryChain two = boundaryChain({0, 1, 2, 0, 2, 3}); // a quad: the diagonal cancels
    EXPECT_TRUE(two.ok);
    EXPECT_EQ(two.edges, (std::vector<DirectedEdge>{{0, 1}, {1, 2}, {2, 3}, {3, 0}}));
    const BoundaryChain folded = boundaryChain({0, 1, 2, 0, 1, 3}); // an edge used twice one way
    EXPECT_FALSE(folded.ok);
}

// A stranger's mesh: triangles with a repeated vertex or no area are patches of their own with
// no level, an edge used by three triangles is not crossed, and an empty mesh has no patch.
TEST(MeshPatches, DegenerateAndNonManifoldTrianglesAreLeftAsTheyAre) {
    Mesh mesh;
    mesh.positions = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(0, 1, 0),
                      vec3(1, 1, 0), vec3(2, 0, 0), vec3(0, 0, 1)};
    mesh.normals.assign(mesh.positions.size(), vec3(0, 0, 1));
    mesh.indices = {0, 1, 2, 1, 3, 2, 1, 1, 2, 0, 1, 4, 0, 1, 5, 1, 0, 5};
    const std::vector<MeshPatch> patches = meshPatches(mesh);
    for (const MeshPatch& patch : patches) {
        for (const std::vector<std::uint32_t>& level : patch.levels)
            EXPECT_TRUE(level.empty()) << "too few triangles to simplify";
        if (std::find(patch.triangles.begin(), patch.triangles.end(), 2u) !=
            patch.triangles.end()) {
            EXPECT_EQ(patch.triangles.size(), 1u) << "the triangle with a repeated vertex";
        }
    }
    std::size_t total = 0;
    for (const MeshPatch& patch : patches)
        total += patch.triangles.size();
    EXPECT_EQ(total, mesh.triangleCount());
    EXPECT_TRUE(meshPatches(Mesh{}).empty());
}

} // namespace
} // namespace shadelab
