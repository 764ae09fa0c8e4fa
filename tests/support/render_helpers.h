#pragma once
// Rendering from tests: a headless context per backend, and the projection of scene points to
// image pixels (rows top to bottom, pixel centres at +0.5) with the Frame's own matrices.
#include <memory>

#include <gtest/gtest.h>

#include "gpu/renderer.h"
#include "shading/frame.h"

namespace shadelab::test {

inline std::unique_ptr<gpu::Context> contextOrSkip(gpu::Backend backend) {
    if (!gpu::backendCompiledIn(backend)) return nullptr;
    return gpu::createHeadlessContext(backend);
}

inline Image renderOn(gpu::Context& context, const Scene& scene, const Frame& frame) {
    gpu::Renderer renderer(context);
    renderer.setScene(scene);
    return renderer.render(frame);
}

// Image coordinates (x right, y down, in pixels) of a world-space point.
inline dvec2 projectToImage(const Frame& frame, const dvec3& world) {
    const dvec4 clip = frame.clipFromEye * frame.eyeFromWorld * dvec4(world, 1.0);
    const dvec3 ndc = dvec3(clip) / clip.w;
    return {(ndc.x + 1.0) * 0.5 * frame.width, (1.0 - (ndc.y + 1.0) * 0.5) * frame.height};
}

inline int luminance(Rgba8 c) { return c.r + c.g + c.b; }

} // namespace shadelab::test
