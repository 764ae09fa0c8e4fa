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

} // namespace shadelab
