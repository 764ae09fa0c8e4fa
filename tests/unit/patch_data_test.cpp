// What the fewer-triangles bound of a file's mesh knows of it whatever the view
// (choice/patch_data.h): exact where the answer is known (a flat grid), a lower bound where it
// must be one (another sheet's distance), and bounded work on a stranger's mesh made to crowd it.
#include <gtest/gtest.h>

#include "choice/patch_data.h"

namespace shadelab::choice {
namespace {

// An n x n grid of quads in the plane z = height, facing +z.
void addGrid(Mesh& mesh, int n, float height) {
    const auto first = static_cast<std::uint32_t>(mesh.positions.size());
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) {
            mesh.positions.push_back(vec3(float(i) / float(n), float(j) / float(n), height));
            mesh.normals.push_back(vec3(0.0f, 0.0f, 1.0f));
        }
    const auto at = [&](int i, int j) {
        return first + static_cast<std::uint32_t>(i * (n + 1) + j);
    };
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            mesh.indices.insert(mesh.indices.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1),
                                                     at(i, j), at(i + 1, j + 1), at(i, j + 1)});
}

TEST(PatchData, AFlatGridLiesOverItsPlaneWithNoGapAndTheSameNormals) {
    Mesh mesh;
    addGrid(mesh, 64, 0.0f);
    const std::shared_ptr<const PatchData> data = patchData(mesh);
    ASSERT_TRUE(data);
    std::size_t levels = 0;
    for (const PatchGeometry& g : data->geometry) {
        EXPECT_TRUE(g.overPlane);
        EXPECT_FALSE(g.crowded);
        EXPECT_NEAR(g.axis.z, 1.0, 1e-12);
        for (const PatchLevelGap& level : g.levels) {
            if (!level.valid) continue; // not kept (a flat patch's first level is its coarsest)
            ++levels;
            EXPECT_LE(level.gap, 1e-7);
            EXPECT_LE(level.phi0, 1e-7);
        }
    }
    EXPECT_GT(levels, data->geometry.size() / 2) << "most patches simplify";
    EXPECT_EQ(patchData(mesh), data) << "kept for the next prediction";
}

// Two sheets 0.01 apart: every patch's distance to another sheet is a lower bound, so at most
// 0.01 (a larger one would let a simplified patch change which sheet is in front).
TEST(PatchData, AnotherSheetIsNeverFartherThanItIs) {
    Mesh mesh;
    addGrid(mesh, 64, 0.0f);
    addGrid(mesh, 64, 0.01f);
    const std::shared_ptr<const PatchData> data = patchData(mesh);
    ASSERT_TRUE(data);
    for (const PatchGeometry& g : data->geometry)
        EXPECT_LE(g.otherSheet, 0.01);
    Mesh one;
    addGrid(one, 64, 0.0f);
    for (const PatchGeometry& g : patchData(one)->geometry)
        EXPECT_GT(g.otherSheet, 0.01) << "one sheet: nothing near but its own neighbours";
}

// A stranger's hub: 5,000 triangles on one edge of a grid (and a stack of 100 layers). Each is
// a crowd, kept as it is, found in bounded work: without the bounds each of the 5,000 patches
// asked for every other's neighbours (1,000 fins took 52 s, and the work grows with the cube),
// and this test would time out.
TEST(PatchData, ACrowdOfPatchesIsKeptAsItIsInBoundedWork) {
    Mesh fins;
    addGrid(fins, 32, 0.0f);
    for (int k = 0; k < 5000; ++k) {
        fins.positions.push_back(vec3(0.0f, 0.0f, 0.001f * float(k + 1)));
        fins.normals.push_back(vec3(1.0f, 0.0f, 0.0f));
        fins.indices.insert(fins.indices.end(),
                            {0u, 1u, static_cast<std::uint32_t>(fins.positions.size() - 1)});
    }
    const std::shared_ptr<const PatchData> hub = patchData(fins);
    ASSERT_TRUE(hub);
    std::size_t crowded = 0;
    for (const PatchGeometry& g : hub->geometry)
        crowded += g.crowded;
    EXPECT_GE(crowded, 5000u);
    Mesh stack;
    for (int layer = 0; layer < 100; ++layer)
        addGrid(stack, 16, 0.0001f * float(layer));
    const std::shared_ptr<const PatchData> layers = patchData(stack);
    ASSERT_TRUE(layers);
    for (const PatchGeometry& g : layers->geometry)
        EXPECT_LE(g.otherSheet, 0.0001);
}

} // namespace
} // namespace shadelab::choice
