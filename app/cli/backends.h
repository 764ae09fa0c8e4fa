#pragma once
// The backends a command can draw with: the two GPU paths (Mesa's llvmpipe through EGL or
// OSMesa) and the CPU reference. One scene, any number of frames.
#include <memory>
#include <string>

#include "core/image.h"
#include "ref/reference_renderer.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::cli {

enum class BackendKind { Egl, Osmesa, Cpu };
BackendKind parseBackend(const std::string& name); // "egl", "osmesa", "cpu"
const char* toString(BackendKind kind);

class SceneRenderer {
public:
    virtual ~SceneRenderer() = default;
    virtual Image render(const Frame& frame) = 0;
    virtual std::string description() const = 0; // "egl: OpenGL ES 3.2 Mesa ..., llvmpipe ..."
};

// Starts the backend (a GL context for egl and osmesa) for `scene`, which must outlive it.
std::unique_ptr<SceneRenderer> makeSceneRenderer(BackendKind kind, const Scene& scene,
                                                 const ref::RefOptions& reference = {});

} // namespace shadelab::cli
