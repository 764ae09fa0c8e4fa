#include "shading/draw_plan.h"

namespace shadelab {

bool drawIsTextured(const Mesh& mesh, const Material& material) {
    return material.baseColorTexture >= 0 && !mesh.texcoords[material.baseColorTexCoord].empty();
}

std::vector<Draw> planDraws(const Scene& scene) {
    std::vector<Draw> draws;
    draws.reserve(scene.instances.size());
    for (const bool blendedPass : {false, true})
        for (const Instance& instance : scene.instances) {
            const Mesh& mesh = scene.meshes[instance.mesh];
            const Material& material = scene.materialOf(mesh);
            const bool blended = material.alphaMode == AlphaMode::Blend;
            if (blended != blendedPass) continue;
            draws.push_back({&instance, &mesh, &material, blended, drawIsTextured(mesh, material), !mesh.colors.empty()});
        }
    return draws;
}

} // namespace shadelab
