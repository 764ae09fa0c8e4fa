#pragma once
// The backends a command can draw with: the two GPU paths (Mesa's llvmpipe through EGL or
// OSMesa) and the CPU reference. One scene, any number of frames.
#include <memory>
#include <string>

#include "core/image.h"
#include "exact/exact_renderer.h"
#include "ref/reference_renderer.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::cli {

enum class BackendKind { Egl, Osmesa, Cpu, Exact };
BackendKind parseBackend(const std::string& name); // "egl", "osmesa", "cpu", "exact"
const char* toString(BackendKind kind);

class SceneRenderer {
public:
    virtual ~SceneRenderer() = default;
    virtual Image render(const Frame& frame) = 0;
    virtual std::string description() const = 0; // "egl: OpenGL ES 3.2 Mesa ..., llvmpipe ..."
};

struct BackendOptions {
    ref::RefOptions reference;  // cpu
    exact::ExactOptions exact;  // exact
};

// Starts the backend (a GL context for egl and osmesa) for `scene`, which must outlive it.
// exact throws Error when a mesh of the scene has no analytic surface.
std::unique_ptr<SceneRenderer> makeSceneRenderer(BackendKind kind, const Scene& scene,
                                                 const BackendOptions& options = {});

} // namespace shadelab::cli
