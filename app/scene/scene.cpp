#include "scene/scene.h"

#include <algorithm>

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

} // namespace shadelab
