#pragma once
// Cracks counted from a mesh's edges: on a closed surface without T-junctions every edge, named
// by its two positions (welded), is used by exactly two triangles.
#include <cstdint>
#include <map>
#include <utility>

#include "scene/normals.h"
#include "scene/scene.h"

namespace shadelab {

inline std::map<std::pair<std::uint32_t, std::uint32_t>, int> edgeUses(const Mesh& mesh) {
    const std::vector<std::uint32_t> welded = weldPositions(mesh.positions);
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
        for (int e = 0; e < 3; ++e) {
            std::uint32_t a = welded[mesh.indices[3 * t + e]],
                          b = welded[mesh.indices[3 * t + (e + 1) % 3]];
            if (a > b) std::swap(a, b);
            ++uses[{a, b}];
        }
    return uses;
}

inline int edgesNotUsedTwice(const Mesh& mesh) {
    int count = 0;
    for (const auto& [edge, n] : edgeUses(mesh))
        count += n != 2;
    return count;
}

// Edges not used twice once the seams' duplicated vertices are one (the builders compute the
// u = 1 column apart from u = 0, a rounding away: sin(2 pi) is not 0).
inline int cracksOf(Mesh mesh) {
    for (vec3& p : mesh.positions)
        p = glm::round(p * 1e5f) / 1e5f;
    return edgesNotUsedTwice(mesh);
}

// Edges used an odd number of times once the seams are one: a hole's or a T-junction's (a
// closed surface uses each edge an even number of times; twice, or four times where two patches
// of a file's mesh both lay a sliver across the seam between them: scene/mesh_patches.h).
inline int holesOf(Mesh mesh) {
    for (vec3& p : mesh.positions)
        p = glm::round(p * 1e5f) / 1e5f;
    int count = 0;
    for (const auto& [edge, n] : edgeUses(mesh))
        count += n % 2;
    return count;
}

} // namespace shadelab
