#include "shading/draw_plan.h"

namespace shadelab {

bool drawIsTextured(const Mesh& mesh, const Material& material) {
    return material.baseColorTexture >= 0 && !mesh.texcoords[material.baseColorTexCoord].empty();
}

std::vector<Draw> planDraws(const Scene& scene) {
    std::vector<Draw> draws;
    draws.reserve(scene.instances.size());
    for (const bool blendedPass : {false, true})
        for (std::size_t i = 0; i < scene.instances.size(); ++i) {
            const Instance& instance = scene.instances[i];
            const Mesh& mesh = scene.meshes[instance.mesh];
            const Material& material = scene.materialOf(mesh);
            const bool blended = material.alphaMode == AlphaMode::Blend;
            if (blended != blendedPass) continue;
            draws.push_back({i, &instance, &mesh, &material, blended,
                             drawIsTextured(mesh, material), !mesh.colors.empty()});
        }
    return draws;
}

ShadingMode drawMode(const Frame& frame, const Draw& draw) {
    return draw.instanceIndex < frame.instanceModes.size() ? frame.instanceModes[draw.instanceIndex]
                                                           : frame.mode;
}

} // namespace shadelab
