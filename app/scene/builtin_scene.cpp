#include "scene/builtin_scene.h"

#include "scene/procedural.h"

namespace shadelab {

Scene builtinScene() {
    Scene scene;
    Material material;
    material.name = "orange";
    material.baseColorFactor = vec4(0.9f, 0.45f, 0.2f, 1.0f);
    scene.materials.push_back(material);
    Mesh sphere = procedural::uvSphere(16, 8);
    sphere.material = 0;
    scene.meshes.push_back(std::move(sphere));
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

} // namespace shadelab
