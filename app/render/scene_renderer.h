#pragma once
// One interface for every headless backend, as the Khronos CTS drives GL and its reference
// through one context: set the scene once (the constructor), draw a frame (what the bench
// times: the frame complete), read it back (timed apart), describe yourself. `render`,
// `compare` and `bench` draw through it; the registry below is the one place a backend name
// becomes a renderer.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "exact/exact_renderer.h"
#include "gpu/platform/context.h"
#include "ref/reference_renderer.h"
#include "render/backend.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::gpu {
class Renderer;
}

namespace shadelab::render {

class SceneRenderer {
public:
    virtual ~SceneRenderer() = default;
    // Makes the renderer's GL context current (nothing for the CPU backends): a process may hold
    // an EGL and an OSMesa context. draw() and readBack() leave it to the caller, so a timed
    // frame times only the frame; render() does it itself.
    virtual void makeCurrent() const {}
    // Draws `frame` to completion (a GPU backend: glFinish, as llvmpipe draws on threads of its
    // own).
    virtual void draw(const Frame& frame) = 0;
    // The image of the last draw(frame): glReadPixels on a GPU backend.
    virtual Image readBack(const Frame& frame) = 0;
    Image render(const Frame& frame) {
        makeCurrent();
        draw(frame);
        return readBack(frame);
    }
    // "egl: OpenGL ES 3.2 Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
    virtual std::string description() const = 0;
};

struct BackendOptions {
    ref::RefOptions reference; // cpu
    exact::ExactOptions exact; // exact
};

// GPU contexts to share between renderers (the bench makes a fresh renderer per first frame,
// on the context it already has): one per GPU backend, started on first use.
//
// With `sharePrograms`, the renderers made on one context also share its compiled shader
// programs, so a process drawing many scenes (a suite's worker) compiles each variant once;
// the bench leaves it off, as its first frame is meant to include compiling.
class GpuContexts {
public:
    explicit GpuContexts(bool sharePrograms = false);
    ~GpuContexts();
    gpu::Context& get(BackendKind kind); // throws Error in one line if the backend cannot start
    // Mesa gives a process two EGL displays, one driver each (gpu/platform/egl_context.cpp):
    // before a third EGL driver is asked for, the least recently used other one is closed, with
    // its programs; `closing` is called first with each backend closed, for the caller to drop
    // the renderers it made on it.
    void makeRoomFor(BackendKind kind, const std::function<void(BackendKind)>& closing = {});
    static constexpr std::size_t kMaxEglDrivers = 2;
    // The renderer whose program cache the context's renderers share; null without sharePrograms.
    const gpu::Renderer* programsOf(BackendKind kind);

private:
    bool sharePrograms_;
    std::map<BackendKind, std::unique_ptr<gpu::Context>> contexts_;
    std::map<BackendKind, std::unique_ptr<gpu::Renderer>> programs_; // before contexts_ goes
    std::map<BackendKind, unsigned long> lastUse_;
    unsigned long uses_ = 0;
};

// The registry: a renderer of `kind` for `scene`, which must outlive it. A GPU renderer starts
// its own context, or takes it from `shared`. exact throws Error when a mesh of the scene has
// no analytic surface.
std::unique_ptr<SceneRenderer> makeSceneRenderer(BackendKind kind, const Scene& scene,
                                                 const BackendOptions& options = {},
                                                 GpuContexts* shared = nullptr);

} // namespace shadelab::render
