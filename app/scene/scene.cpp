#include "scene/scene.h"

#include <algorithm>
#include <cstdint>

namespace shadelab {

void Bounds::add(const dvec3& p) {
    if (empty) {
        min = max = p;
        empty = false;
    } else {
        min = glm::min(min, p);
        max = glm::max(max, p);
    }
}

const Material& Scene::materialOf(const Mesh& mesh) const {
    static const Material defaultMaterial{};
    if (mesh.material < 0 || mesh.material >= static_cast<int>(materials.size()))
        return defaultMaterial;
    return materials[mesh.material];
}

std::size_t Scene::triangleCount() const {
    std::size_t count = 0;
    for (const Instance& instance : instances)
        count += meshes[instance.mesh].triangleCount();
    return count;
}

BoundingSphere boundingSphere(const Scene& scene) {
    Bounds bounds;
    for (const Instance& instance : scene.instances)
        for (const vec3& p : scene.meshes[instance.mesh].positions)
            bounds.add(dvec3(instance.worldFromModel * dvec4(dvec3(p), 1.0)));
    if (bounds.empty) return {};
    BoundingSphere sphere{bounds.center(), 0.0};
    for (const Instance& instance : scene.instances)
        for (const vec3& p : scene.meshes[instance.mesh].positions) {
            const dvec3 world = dvec3(instance.worldFromModel * dvec4(dvec3(p), 1.0));
            sphere.radius = std::max(sphere.radius, glm::length(world - sphere.center));
        }
    return sphere;
}

Mesh withOnlyUsedVertices(const Mesh& mesh, const std::vector<std::uint32_t>& indices) {
    constexpr std::uint32_t kUnused = ~std::uint32_t{0};
    std::vector<std::uint32_t> renumbered(mesh.positions.size(), kUnused);
    std::vector<std::uint32_t> kept;
    Mesh out;
    out.name = mesh.name;
    out.material = mesh.material;
    out.normalsAsInterpolated = mesh.normalsAsInterpolated;
    out.surface = mesh.surface;
    out.grid = mesh.grid;
    out.indices.reserve(indices.size());
    for (std::uint32_t v : indices) {
        if (renumbered[v] == kUnused) {
            renumbered[v] = static_cast<std::uint32_t>(kept.size());
            kept.push_back(v);
        }
        out.indices.push_back(renumbered[v]);
    }
    // Only the values used are copied, not the whole mesh's (a coarse drawing of a million
    // triangles uses a fraction of them).
    const auto pick = [&](const auto& values, auto& into) {
        if (values.empty()) return;
        into.reserve(kept.size());
        for (std::uint32_t v : kept)
            into.push_back(values[v]);
    };
    pick(mesh.positions, out.positions);
    pick(mesh.normals, out.normals);
    pick(mesh.texcoords[0], out.texcoords[0]);
    pick(mesh.texcoords[1], out.texcoords[1]);
    pick(mesh.colors, out.colors);
    return out;
}

} // namespace shadelab
