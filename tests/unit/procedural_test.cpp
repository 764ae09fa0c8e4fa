#include "scene/procedural.h"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

namespace shadelab {
namespace {

using procedural::cube;
using procedural::plane;
using procedural::teapot;
using procedural::torus;
using procedural::uvSphere;

dvec3 positionOf(const Mesh& mesh, std::size_t vertex) { return dvec3(mesh.positions[vertex]); }

// Twice the triangle's area along its counter-clockwise normal.
dvec3 faceNormal(const Mesh& mesh, std::size_t triangle) {
    const dvec3 a = positionOf(mesh, mesh.indices[3 * triangle]);
    const dvec3 b = positionOf(mesh, mesh.indices[3 * triangle + 1]);
    const dvec3 c = positionOf(mesh, mesh.indices[3 * triangle + 2]);
    return glm::cross(b - a, c - a);
}

double longestEdgeSquared(const Mesh& mesh, std::size_t triangle) {
    const dvec3 a = positionOf(mesh, mesh.indices[3 * triangle]);
    const dvec3 b = positionOf(mesh, mesh.indices[3 * triangle + 1]);
    const dvec3 c = positionOf(mesh, mesh.indices[3 * triangle + 2]);
    return std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
}

bool isZeroArea(const Mesh& mesh, std::size_t triangle) {
    return glm::length(faceNormal(mesh, triangle)) <= 1e-9 * longestEdgeSquared(mesh, triangle);
}

// What every generator promises: matching attribute arrays, indices in range, unit normals.
void expectWellFormed(const Mesh& mesh) {
    const std::size_t count = mesh.positions.size();
    ASSERT_GT(count, 0u);
    EXPECT_FALSE(mesh.name.empty());
    ASSERT_EQ(mesh.normals.size(), count);
    ASSERT_EQ(mesh.texcoords[0].size(), count);
    EXPECT_TRUE(mesh.texcoords[1].empty());
    EXPECT_TRUE(mesh.colors.empty());
    ASSERT_EQ(mesh.indices.size() % 3, 0u);
    ASSERT_GT(mesh.indices.size(), 0u);
    for (std::uint32_t index : mesh.indices)
        ASSERT_LT(index, count);
    for (std::size_t i = 0; i < count; ++i) {
        const vec3& normal = mesh.normals[i];
        ASSERT_TRUE(std::isfinite(normal.x) && std::isfinite(normal.y) && std::isfinite(normal.z))
            << mesh.name << " vertex " << i;
        EXPECT_NEAR(glm::length(normal), 1.0f, 1e-5f) << mesh.name << " vertex " << i;
        const vec3& p = mesh.positions[i];
        ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    }
}

// Counter-clockwise seen from the side the normals point to: the geometric normal of each
// triangle agrees with the mean of its vertex normals. Returns how many triangles had zero area
// and so no direction to compare.
std::size_t expectWindingMatchesNormals(const Mesh& mesh) {
    std::size_t zeroArea = 0;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        if (isZeroArea(mesh, t)) {
            ++zeroArea;
            continue;
        }
        const dvec3 meanNormal = dvec3(mesh.normals[mesh.indices[3 * t]]) +
                                 dvec3(mesh.normals[mesh.indices[3 * t + 1]]) +
                                 dvec3(mesh.normals[mesh.indices[3 * t + 2]]);
        EXPECT_GT(glm::dot(glm::normalize(faceNormal(mesh, t)), meanNormal), 0.0)
            << mesh.name << " triangle " << t;
    }
    return zeroArea;
}

void expectNoZeroAreaTriangles(const Mesh& mesh) {
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        EXPECT_FALSE(isZeroArea(mesh, t)) << mesh.name << " triangle " << t;
}

// Outward from a centre: the normal leans away from it.
void expectOutwardFrom(const Mesh& mesh, std::size_t vertex, const dvec3& center,
                       double minimumCosine = 0.0) {
    const dvec3 away = glm::normalize(positionOf(mesh, vertex) - center);
    EXPECT_GT(glm::dot(dvec3(mesh.normals[vertex]), away), minimumCosine)
        << mesh.name << " vertex " << vertex;
}

void expectTexcoordsSpanUnitSquare(const Mesh& mesh) {
    vec2 low(1e9f), high(-1e9f);
    for (const vec2& t : mesh.texcoords[0]) {
        low = glm::min(low, t);
        high = glm::max(high, t);
    }
    EXPECT_FLOAT_EQ(low.x, 0.0f) << mesh.name;
    EXPECT_FLOAT_EQ(low.y, 0.0f) << mesh.name;
    EXPECT_FLOAT_EQ(high.x, 1.0f) << mesh.name;
    EXPECT_FLOAT_EQ(high.y, 1.0f) << mesh.name;
}

Bounds boundsOf(const Mesh& mesh) {
    Bounds bounds;
    for (const vec3& p : mesh.positions)
        bounds.add(dvec3(p));
    return bounds;
}

TEST(ProceduralSphere, CountsFollowTheFormula) {
    const Mesh sphere = uvSphere(16, 8);
    EXPECT_EQ(sphere.positions.size(), 7u * 17u + 2u * 16u);
    EXPECT_EQ(sphere.triangleCount(), 2u * 16u * 7u);
    const Mesh smallest = uvSphere(3, 2);
    EXPECT_EQ(smallest.positions.size(), 1u * 4u + 2u * 3u);
    EXPECT_EQ(smallest.triangleCount(), 6u);
}

TEST(ProceduralSphere, IsAWellFormedOutwardSphere) {
    for (const auto& [segments, rings] : {std::pair{16, 8}, {3, 2}, {32, 17}}) {
        const float radius = 2.5f;
        const Mesh sphere = uvSphere(segments, rings, radius);
        SCOPED_TRACE(testing::Message() << segments << " x " << rings);
        expectWellFormed(sphere);
        for (std::size_t i = 0; i < sphere.positions.size(); ++i) {
            EXPECT_NEAR(glm::length(sphere.positions[i]), radius, 1e-5f) << "vertex " << i;
            // Analytic normals: exactly the radial direction.
            EXPECT_GT(glm::dot(sphere.normals[i], glm::normalize(sphere.positions[i])), 0.99999f);
            expectOutwardFrom(sphere, i, dvec3(0.0));
        }
        EXPECT_EQ(expectWindingMatchesNormals(sphere), 0u);
        expectNoZeroAreaTriangles(sphere);
        expectTexcoordsSpanUnitSquare(sphere);
        const Bounds bounds = boundsOf(sphere);
        EXPECT_NEAR(bounds.max.y, radius, 1e-6);
        EXPECT_NEAR(bounds.min.y, -radius, 1e-6);
    }
}

TEST(ProceduralSphere, TextureReadsUnmirroredFromOutside) {
    // On the front (+Z) u must grow towards +X and v towards -Y, as a picture's right and down.
    const Mesh sphere = uvSphere(16, 8);
    for (std::size_t t = 0; t < sphere.triangleCount(); ++t) {
        const std::uint32_t* corner = &sphere.indices[3 * t];
        const vec2 t0 = sphere.texcoords[0][corner[0]], t1 = sphere.texcoords[0][corner[1]],
                   t2 = sphere.texcoords[0][corner[2]];
        // Signed area in (u, -v): positive when the texture is not mirrored relative to the
        // counter-clockwise winding.
        const vec2 e1 = t1 - t0, e2 = t2 - t0;
        EXPECT_GT(e2.x * e1.y - e1.x * e2.y, 0.0f) << "triangle " << t;
    }
}

TEST(ProceduralCube, HasFourVerticesPerFaceAndTwelveTriangles) {
    const Mesh box = cube(1.5f);
    expectWellFormed(box);
    EXPECT_EQ(box.positions.size(), 24u);
    EXPECT_EQ(box.triangleCount(), 12u);
    for (std::size_t i = 0; i < box.positions.size(); ++i) {
        const vec3& p = box.positions[i];
        EXPECT_FLOAT_EQ(std::abs(p.x), 1.5f);
        EXPECT_FLOAT_EQ(std::abs(p.y), 1.5f);
        EXPECT_FLOAT_EQ(std::abs(p.z), 1.5f);
        // A face normal: one axis, and the vertex lies on that face.
        const vec3& n = box.normals[i];
        EXPECT_FLOAT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0f);
        EXPECT_FLOAT_EQ(glm::dot(n, p), 1.5f);
        expectOutwardFrom(box, i, dvec3(0.0));
    }
    EXPECT_EQ(expectWindingMatchesNormals(box), 0u);
    expectNoZeroAreaTriangles(box);
    expectTexcoordsSpanUnitSquare(box);
    // Each face: its four corners share the normal and cover the whole texture.
    for (std::size_t face = 0; face < 6; ++face) {
        vec2 sum(0.0f);
        for (std::size_t k = 0; k < 4; ++k) {
            EXPECT_EQ(box.normals[4 * face + k], box.normals[4 * face]);
            sum += box.texcoords[0][4 * face + k];
        }
        EXPECT_EQ(sum, vec2(2.0f, 2.0f));
    }
}

TEST(ProceduralTorus, IsAWellFormedOutwardTorus) {
    const float majorRadius = 1.0f, minorRadius = 0.35f;
    const Mesh ring = torus(48, 24, majorRadius, minorRadius);
    expectWellFormed(ring);
    EXPECT_EQ(ring.positions.size(), 49u * 25u);
    EXPECT_EQ(ring.triangleCount(), 2u * 48u * 24u);
    for (std::size_t i = 0; i < ring.positions.size(); ++i) {
        // The centre that matters is the tube's: the nearest point of the core circle.
        const dvec3 p = positionOf(ring, i);
        const dvec3 tubeCenter =
            static_cast<double>(majorRadius) * glm::normalize(dvec3(p.x, 0.0, p.z));
        EXPECT_NEAR(glm::length(p - tubeCenter), minorRadius, 1e-5);
        expectOutwardFrom(ring, i, tubeCenter, 0.99999);
    }
    EXPECT_EQ(expectWindingMatchesNormals(ring), 0u);
    expectNoZeroAreaTriangles(ring);
    expectTexcoordsSpanUnitSquare(ring);
    const Bounds bounds = boundsOf(ring);
    EXPECT_NEAR(bounds.max.x, 1.35, 1e-5);
    EXPECT_NEAR(bounds.max.y, 0.35, 1e-3);
    EXPECT_NEAR(bounds.min.y, -0.35, 1e-3);
}

TEST(ProceduralPlane, FacesUpAndSpansTheTexture) {
    const Mesh floor = plane(8, 2.0f);
    expectWellFormed(floor);
    EXPECT_EQ(floor.positions.size(), 81u);
    EXPECT_EQ(floor.triangleCount(), 128u);
    for (std::size_t i = 0; i < floor.positions.size(); ++i) {
        EXPECT_EQ(floor.positions[i].y, 0.0f);
        EXPECT_EQ(floor.normals[i], vec3(0.0f, 1.0f, 0.0f));
        // u along +X, v along +Z.
        EXPECT_NEAR(floor.texcoords[0][i].x, (floor.positions[i].x + 2.0f) / 4.0f, 1e-6f);
        EXPECT_NEAR(floor.texcoords[0][i].y, (floor.positions[i].z + 2.0f) / 4.0f, 1e-6f);
    }
    EXPECT_EQ(expectWindingMatchesNormals(floor), 0u);
    expectNoZeroAreaTriangles(floor);
    expectTexcoordsSpanUnitSquare(floor);
    for (std::size_t t = 0; t < floor.triangleCount(); ++t)
        EXPECT_GT(faceNormal(floor, t).y, 0.0) << "triangle " << t << " faces down";
    const Bounds bounds = boundsOf(floor);
    EXPECT_EQ(bounds.min, dvec3(-2.0, 0.0, -2.0));
    EXPECT_EQ(bounds.max, dvec3(2.0, 0.0, 2.0));
}

TEST(ProceduralPlane, SingleQuad) {
    const Mesh quad = plane(1, 1.0f);
    expectWellFormed(quad);
    EXPECT_EQ(quad.positions.size(), 4u);
    EXPECT_EQ(quad.triangleCount(), 2u);
    EXPECT_EQ(expectWindingMatchesNormals(quad), 0u);
}

constexpr int kTeapotPatches = 32;

std::size_t teapotVertex(int tessellation, int patch, int i, int j) {
    const int side = tessellation + 1;
    return static_cast<std::size_t>(patch * side * side + i * side + j);
}

TEST(ProceduralTeapot, CountsFollowTheFormula) {
    for (int tessellation : {2, 3, 8}) {
        const Mesh pot = teapot(tessellation);
        const std::size_t t = static_cast<std::size_t>(tessellation);
        EXPECT_EQ(pot.positions.size(), 32u * (t + 1) * (t + 1));
        EXPECT_EQ(pot.triangleCount(), 64u * t * t - 8u * t);
    }
}

TEST(ProceduralTeapot, HasTheClassicDimensionsYUp) {
    const Bounds bounds = boundsOf(teapot(16));
    EXPECT_NEAR(bounds.min.x, -3.0, 1e-4);  // handle
    EXPECT_NEAR(bounds.max.x, 3.434, 0.01); // spout tip
    EXPECT_NEAR(bounds.min.y, 0.0, 1e-6);   // stands on y = 0
    EXPECT_NEAR(bounds.max.y, 3.15, 1e-4);  // lid knob
    EXPECT_NEAR(bounds.min.z, -2.0, 1e-4);  // widest part of the body
    EXPECT_NEAR(bounds.max.z, 2.0, 1e-4);
}

TEST(ProceduralTeapot, NormalsAreUnitAndWindingAgrees) {
    // From 3 on: at 2 the spout's curled lip is one chord per half-patch, and the corner
    // normals there cannot agree with it.
    for (int tessellation : {3, 8, 16}) {
        SCOPED_TRACE(testing::Message() << "tessellation " << tessellation);
        const Mesh pot = teapot(tessellation);
        expectWellFormed(pot);
        // Zero-area triangles are not generated, so none is skipped here.
        EXPECT_EQ(expectWindingMatchesNormals(pot), 0u);
        expectTexcoordsSpanUnitSquare(pot);
    }
}

TEST(ProceduralTeapot, NormalsPointOutOfTheBody) {
    const int tessellation = 8;
    const int side = tessellation + 1;
    const Mesh pot = teapot(tessellation);
    // Body (patches 4-11): away from the Y axis at the vertex's height.
    for (int patch = 4; patch < 12; ++patch)
        for (int k = 0; k < side * side; ++k) {
            const std::size_t vertex = teapotVertex(tessellation, patch, k / side, k % side);
            expectOutwardFrom(pot, vertex, dvec3(0.0, pot.positions[vertex].y, 0.0), 0.5);
        }
    // Lid and bottom (24-31): away from a point inside the pot.
    for (int patch = 24; patch < kTeapotPatches; ++patch)
        for (int k = 0; k < side * side; ++k)
            expectOutwardFrom(pot, teapotVertex(tessellation, patch, k / side, k % side),
                              dvec3(0.0, 1.5, 0.0), 0.3);
    // Handle (12-15, two patches per cross-section): away from each cross-section's centre.
    for (int firstPatch : {12, 14})
        for (int i = 0; i < side; ++i) {
            dvec3 center(0.0);
            for (int patch = firstPatch; patch < firstPatch + 2; ++patch)
                for (int j = 0; j < side; ++j)
                    center += positionOf(pot, teapotVertex(tessellation, patch, i, j));
            center /= 2.0 * side;
            for (int patch = firstPatch; patch < firstPatch + 2; ++patch)
                for (int j = 0; j < side; ++j)
                    expectOutwardFrom(pot, teapotVertex(tessellation, patch, i, j), center, 0.5);
        }
}

TEST(ProceduralTeapot, CollapsedPatchEdgesGetTheLimitNormal) {
    const int tessellation = 8;
    const Mesh pot = teapot(tessellation);
    // Row u = 0 of the knob patches is the top of the lid, of the bottom patches the centre
    // of the base: both flat there.
    for (int j = 0; j <= tessellation; ++j) {
        for (int patch = 20; patch < 24; ++patch) {
            const std::size_t top = teapotVertex(tessellation, patch, 0, j);
            EXPECT_NEAR(pot.positions[top].y, 3.15f, 1e-5f);
            EXPECT_GT(pot.normals[top].y, 0.9999f) << "patch " << patch << " column " << j;
        }
        for (int patch = 28; patch < 32; ++patch) {
            const std::size_t bottom = teapotVertex(tessellation, patch, 0, j);
            EXPECT_NEAR(glm::length(pot.positions[bottom]), 0.0f, 1e-6f);
            EXPECT_LT(pot.normals[bottom].y, -0.9999f) << "patch " << patch << " column " << j;
        }
    }
}

TEST(ProceduralTeapot, PatchSeamsMeet) {
    // Neighbouring patches share their boundary control points, so the evaluated seams agree:
    // body patch k's last column meets patch k + 1's first column.
    const int tessellation = 8;
    const Mesh pot = teapot(tessellation);
    for (int group : {0, 4, 8, 20, 24, 28})
        for (int k = 0; k < 4; ++k) {
            const int patch = group + k, next = group + (k + 1) % 4;
            for (int i = 0; i <= tessellation; ++i) {
                const vec3 a = pot.positions[teapotVertex(tessellation, patch, i, tessellation)];
                const vec3 b = pot.positions[teapotVertex(tessellation, next, i, 0)];
                EXPECT_LT(glm::length(a - b), 1e-5f) << "patches " << patch << ", " << next;
            }
        }
}

} // namespace
} // namespace shadelab
