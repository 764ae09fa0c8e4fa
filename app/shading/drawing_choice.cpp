#include "shading/drawing_choice.h"

#include "core/error.h"
#include "scene/normals.h"
#include "scene/subdivision.h"

namespace shadelab {

bool DrawingChoice::subdivides() const {
    if (mode != ShadingMode::Gouraud) return false;
    for (int level : levels)
        if (level > 1) return true;
    return false;
}

Scene withChoices(Scene scene, Frame& frame, std::span<const DrawingChoice> choices) {
    if (choices.size() != scene.instances.size())
        throw Error("{} drawing choices for {} instances", choices.size(), scene.instances.size());
    frame.instanceModes.clear();
    for (std::size_t i = 0; i < choices.size(); ++i) {
        const DrawingChoice& choice = choices[i];
        frame.instanceModes.push_back(choice.mode);
        if (!choice.subdivides()) continue;
        Instance& instance = scene.instances[i];
        // The normals Gouraud and Phong would use (--normals), then Phong's at every new vertex.
        const Mesh source = withNormals(scene.meshes[instance.mesh], frame.normals);
        const dmat3 normalMatrix = instanceMatrices(frame, instance).normalEyeFromModel;
        Subdivided cut = subdivide(source, choice.levels, normalMatrix, samplesTexture(scene, source));
        scene.meshes.push_back(std::move(cut.mesh));
        instance.mesh = static_cast<int>(scene.meshes.size() - 1);
    }
    return scene;
}

} // namespace shadelab
