#pragma once
// The draws of a scene and the order they go in, which the GPU renderer and the CPU reference
// both follow (the exact backend resolves visibility per ray and needs no order): opaque and
// masked instances in scene order, then blended ones, depth-tested without writing depth, with
// GL's SRC_ALPHA, ONE_MINUS_SRC_ALPHA (colour) and ONE, ONE_MINUS_SRC_ALPHA (alpha).
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab {

// A base colour texture, and the texture coordinates it names: the draw samples it (HAS_TEXTURE).
bool drawIsTextured(const Mesh& mesh, const Material& material);

struct Draw {
    std::size_t instanceIndex = 0; // in Scene::instances
    const Instance* instance = nullptr;
    const Mesh* mesh = nullptr;
    const Material* material = nullptr;
    bool blended = false;      // alphaMode BLEND: after every other draw
    bool textured = false;     // drawIsTextured
    bool vertexColors = false; // COLOR_0 (HAS_VERTEX_COLOR)
};

std::vector<Draw> planDraws(const Scene& scene);

// The mode a draw is drawn in: its instance's in Frame::instanceModes, else Frame::mode.
ShadingMode drawMode(const Frame& frame, const Draw& draw);

} // namespace shadelab
