// Generated normals against hand-computed ones.
#include <gtest/gtest.h>

#include "scene/normals.h"

namespace shadelab {
namespace {

void expectNear(const vec3& actual, const vec3& expected, float tolerance = 1e-6f) {
    EXPECT_NEAR(actual.x, expected.x, tolerance) << "x";
    EXPECT_NEAR(actual.y, expected.y, tolerance) << "y";
    EXPECT_NEAR(actual.z, expected.z, tolerance) << "z";
}

TEST(Normals, FaceNormalFollowsTheWinding) {
    expectNear(faceNormal({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), {0, 0, 1});  // counter-clockwise
    expectNear(faceNormal({0, 0, 0}, {0, 1, 0}, {1, 0, 0}), {0, 0, -1}); // clockwise
    expectNear(faceNormal({0, 0, 0}, {1, 1, 1}, {2, 2, 2}), {0, 0, 0});  // zero area
}

// Three faces of a cube meeting at the corner (1,1,1), each split into two triangles, the
// vertices of every face separate (as in a real mesh): averaging welds the corner and, with
// three right angles there, gives normalize(1,1,1).
TEST(Normals, AveragedNormalOfACubeCornerIsTheDiagonal) {
    Mesh mesh;
    const auto quad = [&](vec3 a, vec3 b, vec3 c, vec3 d) { // counter-clockwise seen from outside
        const auto base = static_cast<std::uint32_t>(mesh.positions.size());
        for (const vec3& p : {a, b, c, d})
            mesh.positions.push_back(p);
        for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
            mesh.indices.push_back(base + i);
    };
    quad({1, 0, 0}, {1, 1, 0}, {1, 1, 1}, {1, 0, 1}); // +X
    quad({0, 1, 0}, {0, 1, 1}, {1, 1, 1}, {1, 1, 0}); // +Y
    quad({0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}); // +Z
    const std::vector<vec3> normals = averagedNormals(mesh);
    const vec3 diagonal = glm::normalize(vec3(1, 1, 1));
    for (std::size_t i = 0; i < mesh.positions.size(); ++i)
        if (mesh.positions[i] == vec3(1, 1, 1)) expectNear(normals[i], diagonal);
    // (1,0,0) lies on +X only: its normal is +X.
    expectNear(normals[0], {1, 0, 0});
}

// A vertex where one face is split into many thin triangles: angle weighting is not swayed by
// the split (area or count weighting would be).
TEST(Normals, AngleWeightingIgnoresHowAFaceIsSplit) {
    Mesh mesh;
    // Corner at the origin. Face A in the XY plane (normal +Z) as a fan of 8 slivers; face B
    // in the XZ plane (normal +Y) as one triangle.
    mesh.positions.push_back({0, 0, 0});
    const int slivers = 8;
    for (int i = 0; i <= slivers; ++i) {
        const float a = static_cast<float>(i) / slivers * 1.5707964f;
        mesh.positions.push_back({std::cos(a), std::sin(a), 0});
    }
    for (std::uint32_t i = 1; i <= slivers; ++i)
        mesh.indices.insert(mesh.indices.end(), {0, i, i + 1});
    // Face B: (0,0,0), (0,0,1), (1,0,0): normal cross((0,0,1), (1,0,0)) = (0,1,0).
    const auto b = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.insert(mesh.positions.end(), {{0, 0, 1}, {1, 0, 0}});
    mesh.indices.insert(mesh.indices.end(), {0, b, b + 1});
    const std::vector<vec3> normals = averagedNormals(mesh);
    // Both faces meet the origin at 90 degrees: equal weights, normal halfway between +Z and +Y.
    expectNear(normals[0], glm::normalize(vec3(0, 1, 1)), 1e-5f);
}

TEST(Normals, UnsharingGivesEveryCornerItsOwnVertex) {
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    mesh.texcoords[0] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
    mesh.indices = {0, 1, 2, 2, 1, 3};
    const Mesh unshared = unshareVertices(mesh);
    ASSERT_EQ(unshared.positions.size(), 6u);
    EXPECT_EQ(unshared.indices, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(unshared.positions[3], vec3(0, 1, 0));
    EXPECT_EQ(unshared.texcoords[0][5], vec2(1, 1));
    const FaceAttributes faces = faceAttributes(unshared);
    expectNear(faces.centroids[0], vec3(1.0f / 3, 1.0f / 3, 0));
    expectNear(faces.centroids[4], vec3(2.0f / 3, 2.0f / 3, 0));
    for (const vec3& n : faces.normals)
        expectNear(n, {0, 0, 1});
}

TEST(Normals, FileNormalsFallBackToFaceNormalsWhenAbsent) {
    Mesh mesh;
    mesh.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
    mesh.indices = {0, 1, 2};
    const Mesh out = withNormals(mesh, NormalSource::File);
    ASSERT_EQ(out.normals.size(), 3u);
    expectNear(out.normals[0], {0, 0, -1});
    mesh.normals = {{1, 0, 0}, {1, 0, 0}, {1, 0, 0}};
    EXPECT_EQ(withNormals(mesh, NormalSource::File).normals, mesh.normals);
}

} // namespace
} // namespace shadelab
