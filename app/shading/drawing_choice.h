#pragma once
// What `--mode auto` decides for each instance, and the scene and frame that draw it
// (docs/auto.md): a mode, and for Gouraud a subdivision level per triangle (scene/subdivision.h).
#include <span>
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab {

struct DrawingChoice {
    ShadingMode mode = ShadingMode::Phong;
    std::vector<int> levels; // Gouraud only: per triangle of the instance's mesh; empty: as it is

    bool subdivides() const;
};

// `scene` with each instance drawn as `choices` says (one per instance): an instance whose
// choice subdivides gets a mesh of its own, cut with the normal matrix it has in `frame`
// (Phong's normals depend on it) and appended to the meshes; the originals stay. `frame`'s
// instanceModes are set to the chosen modes. Throws Error when a choice does not fit its mesh.
Scene withChoices(Scene scene, Frame& frame, std::span<const DrawingChoice> choices);

} // namespace shadelab
