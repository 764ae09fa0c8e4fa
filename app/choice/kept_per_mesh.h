#pragma once
// What a bound needs of a mesh whatever the view (choice/chart_data.h, choice/patch_data.h),
// computed once per mesh and kept for the next prediction (the viewer predicts again as the
// camera moves): the last few meshes' data, by their contents.
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string_view>
#include <tuple>

#include "scene/scene.h"

namespace shadelab::choice {

// The data `build(mesh)` makes (none: null), from the last four meshes' kept where this mesh's
// positions, normals and indices hash and count the same. One cache per Data type.
template <typename Data, typename Build>
std::shared_ptr<const Data> keptPerMesh(const Mesh& mesh, const Build& build) {
    using Key = std::tuple<std::size_t, std::size_t, std::size_t>; // hash, vertices, indices
    static std::mutex mutex;
    static std::deque<std::pair<Key, std::shared_ptr<const Data>>> kept;
    const auto bytes = [](const auto& values) {
        return std::string_view(reinterpret_cast<const char*>(values.data()),
                                values.size() * sizeof(values[0]));
    };
    const Key key{std::hash<std::string_view>{}(bytes(mesh.positions)) ^
                      (std::hash<std::string_view>{}(bytes(mesh.normals)) * 31) ^
                      (std::hash<std::string_view>{}(bytes(mesh.indices)) * 131),
                  mesh.positions.size(), mesh.indices.size()};
    {
        const std::lock_guard lock(mutex);
        for (const auto& [k, data] : kept)
            if (k == key) return data;
    }
    std::shared_ptr<const Data> built = build(mesh);
    if (!built) return nullptr;
    const std::lock_guard lock(mutex);
    kept.emplace_front(key, built);
    if (kept.size() > 4) kept.pop_back();
    return built;
}

} // namespace shadelab::choice
