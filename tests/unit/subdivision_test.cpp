// Adaptive subdivision: crack-free by construction, positions in the triangle's plane, and the
// attributes Phong would interpolate at each new vertex.
#include <set>
#include <tuple>

#include <gtest/gtest.h>

#include <map>
#include <random>

#include "core/error.h"
#include "core/math.h"
#include "scene/normals.h"
#include "scene/procedural.h"
#include "scene/subdivision.h"
#include "support/mesh_edges.h"

namespace shadelab {
namespace {

Mesh oneTriangle() {
    Mesh mesh;
    mesh.name = "triangle";
    mesh.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}};
    mesh.normals = {{0, 0, 1}, glm::normalize(vec3(1, 0, 1)), glm::normalize(vec3(0, 1, 1))};
    mesh.texcoords[0] = {{0, 0}, {1, 0}, {0, 1}};
    mesh.indices = {0, 1, 2};
    return mesh;
}

double area(const Mesh& mesh, std::size_t t) {
    const dvec3 a(mesh.positions[mesh.indices[3 * t]]), b(mesh.positions[mesh.indices[3 * t + 1]]),
        c(mesh.positions[mesh.indices[3 * t + 2]]);
    return 0.5 * glm::length(glm::cross(b - a, c - a));
}

TEST(Subdivision, AUniformLevelCutsATriangleIntoLevelSquaredInItsPlane) {
    const Mesh mesh = oneTriangle();
    for (int level : {1, 2, 3, 7}) {
        const int levels[] = {level};
        const Subdivided out = subdivide(mesh, levels, dmat3(1.0), false);
        ASSERT_EQ(out.mesh.triangleCount(), static_cast<std::size_t>(level * level));
        EXPECT_EQ(out.parentTriangle, std::vector<std::uint32_t>(level * level, 0u));
        double total = 0.0;
        for (std::size_t t = 0; t < out.mesh.triangleCount(); ++t) {
            total += area(out.mesh, t);
            // Counter-clockwise like its parent: the normal of every piece is +Z.
            EXPECT_GT(faceNormal(out.mesh.positions[out.mesh.indices[3 * t]],
                                 out.mesh.positions[out.mesh.indices[3 * t + 1]],
                                 out.mesh.positions[out.mesh.indices[3 * t + 2]])
                          .z,
                      0.99f);
        }
        EXPECT_NEAR(total, 1.0, 1e-6);
        for (const vec3& p : out.mesh.positions)
            EXPECT_EQ(p.z, 0.0f);
        EXPECT_EQ(out.mesh.positions.size(),
                  static_cast<std::size_t>((level + 1) * (level + 2) / 2));
    }
}

TEST(Subdivision, NewVerticesCarryPhongsInterpolatedNormalNotRenormalised) {
    const Mesh mesh = oneTriangle();
    // A non-uniform scale: the eye-space normals are normalised before they are blended, as
    // phong.vert normalises and phong.frag interpolates.
    const dmat3 eyeNormalFromModel =
        glm::transpose(glm::inverse(dmat3(glm::scale(dmat4(1.0), dvec3(1, 3, 0.5)))));
    const int levels[] = {4};
    const Subdivided out = subdivide(mesh, levels, eyeNormalFromModel, false);
    const auto eye = [&](const vec3& n) { return glm::normalize(eyeNormalFromModel * dvec3(n)); };
    bool sawShortNormal = false;
    for (std::size_t i = 0; i < out.mesh.positions.size(); ++i) {
        const dvec3 p(out.mesh.positions[i]);
        // Barycentric weights of p in the parent (0,0,0), (2,0,0), (0,1,0).
        const double w1 = p.x / 2.0, w2 = p.y, w0 = 1.0 - w1 - w2;
        const dvec3 expected =
            eye(mesh.normals[0]) * w0 + eye(mesh.normals[1]) * w1 + eye(mesh.normals[2]) * w2;
        const dvec3 got = eyeNormalFromModel * dvec3(out.mesh.normals[i]);
        EXPECT_NEAR(glm::length(got - expected), 0.0, 1e-6) << i;
        sawShortNormal |= glm::length(got) < 0.99;
        EXPECT_NEAR(out.mesh.texcoords[0][i].x, w1, 1e-6);
        EXPECT_NEAR(out.mesh.texcoords[0][i].y, w2, 1e-6);
    }
    EXPECT_TRUE(sawShortNormal) << "inside the triangle the blended normal is shorter than 1";
}

// uvSphere's seam vertices (u = 0 and u = 1) differ in their last bits; snapped to a grid the
// sphere is closed, welded by position.
Mesh closedSphere() {
    Mesh sphere = withNormals(procedural::uvSphere(8, 6), NormalSource::File);
    for (vec3& p : sphere.positions)
        p = glm::round(p * 65536.0f) / 65536.0f;
    return sphere;
}

TEST(Subdivision, NeighboursAgreeOnEveryEdgeWhateverTheirLevels) {
    const Mesh sphere = closedSphere();
    ASSERT_EQ(edgesNotUsedTwice(sphere), 0);
    std::mt19937 random(3);
    std::vector<int> levels(sphere.triangleCount());
    for (int& level : levels)
        level = 1 + static_cast<int>(random() % 5);
    const Subdivided out = subdivide(sphere, levels, dmat3(1.0), false);
    EXPECT_GT(out.mesh.triangleCount(), sphere.triangleCount() * 3);
    EXPECT_EQ(edgesNotUsedTwice(out.mesh), 0) << "a T-junction leaves a crack";

    // The negative control: each triangle cut on its own level (no agreement on shared edges)
    // leaves T-junctions that the same count finds.
    Mesh separately;
    for (std::size_t t = 0; t < sphere.triangleCount(); ++t) {
        Mesh one;
        for (int c = 0; c < 3; ++c) {
            one.positions.push_back(sphere.positions[sphere.indices[3 * t + c]]);
            one.normals.push_back(sphere.normals[sphere.indices[3 * t + c]]);
        }
        one.indices = {0, 1, 2};
        const int level[] = {levels[t]};
        const Mesh piece = subdivide(one, level, dmat3(1.0), false).mesh;
        const auto base = static_cast<std::uint32_t>(separately.positions.size());
        separately.positions.insert(separately.positions.end(), piece.positions.begin(),
                                    piece.positions.end());
        for (std::uint32_t i : piece.indices)
            separately.indices.push_back(base + i);
    }
    EXPECT_GT(edgesNotUsedTwice(separately), 0);
}

TEST(Subdivision, TheSurfaceItCoversIsTheOriginalOne) {
    const Mesh sphere = withNormals(procedural::uvSphere(8, 6), NormalSource::File);
    std::vector<int> levels(sphere.triangleCount(), 1);
    for (std::size_t t = 0; t < levels.size(); t += 3)
        levels[t] = 6;
    const Subdivided out = subdivide(sphere, levels, dmat3(1.0), false);
    std::vector<double> parentArea(sphere.triangleCount(), 0.0);
    for (std::size_t t = 0; t < out.mesh.triangleCount(); ++t)
        parentArea[out.parentTriangle[t]] += area(out.mesh, t);
    for (std::size_t t = 0; t < sphere.triangleCount(); ++t)
        EXPECT_NEAR(parentArea[t], area(sphere, t), 1e-6 * (1.0 + area(sphere, t))) << t;
}

// A contour (an edge whose triangles face the eye differently) is not cut: its two ends stay
// its only vertices, so the silhouette covers the pixels it covered; with every triangle facing
// the same way the same edge is cut. The sphere seen from +z: its triangles facing +z are front.
TEST(Subdivision, AContourIsNotCut) {
    const Mesh sphere = closedSphere();
    std::vector<char> facing(sphere.triangleCount());
    for (std::size_t t = 0; t < sphere.triangleCount(); ++t) {
        const dvec3 a(sphere.positions[sphere.indices[3 * t]]),
            b(sphere.positions[sphere.indices[3 * t + 1]]),
            c(sphere.positions[sphere.indices[3 * t + 2]]);
        facing[t] = glm::cross(b - a, c - a).z > 0.0 ? 1 : 0;
    }
    const std::vector<int> levels(sphere.triangleCount(), 4);
    const Subdivided seen = subdivide(sphere, levels, dmat3(1.0), false, facing);
    const Subdivided blind = subdivide(sphere, levels, dmat3(1.0), false);
    EXPECT_EQ(edgesNotUsedTwice(seen.mesh), 0) << "no crack where cut meets whole";
    // Vertices on the plane z = 0 (the contour, through the sphere's equator of edges): the
    // whole contour keeps only the original ones.
    const auto onContour = [](const Mesh& m) {
        std::set<std::tuple<float, float, float>> points;
        for (const vec3& p : m.positions)
            if (std::abs(p.z) < 1e-6f) points.insert({p.x, p.y, p.z});
        return points.size();
    };
    std::size_t original = onContour(sphere);
    ASSERT_GT(original, 0u);
    EXPECT_EQ(onContour(seen.mesh), original);
    EXPECT_GT(onContour(blind.mesh), original); // the negative control: blind to facing, it is cut
}

TEST(Subdivision, RefusesWhatWouldExceedItsLimitAndMeshesWithoutNormals) {
    Mesh noNormals = oneTriangle();
    noNormals.normals.clear();
    const int one[] = {1};
    EXPECT_THROW(subdivide(noNormals, one, dmat3(1.0), false), Error);
    const Mesh sphere = withNormals(procedural::uvSphere(128, 64), NormalSource::File);
    const std::vector<int> levels(sphere.triangleCount(), kMaxSubdivisionLevel);
    try {
        subdivide(sphere, levels, dmat3(1.0), false);
        FAIL() << "subdivided past the limit";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("more than shadelab's limit"), std::string::npos)
            << e.what();
    }
}

} // namespace
} // namespace shadelab
