#include "render/scene_renderer.h"

#include <algorithm>

#include "gpu/renderer.h"

namespace shadelab::render {
namespace {

// A fresh context for a GPU backend: OSMesa, or EGL with the backend's driver.
std::unique_ptr<gpu::Context> startContext(BackendKind kind) {
    if (isEgl(kind)) return gpu::createEglContext(glDriverOf(kind));
    return gpu::createHeadlessContext(gpuBackendOf(kind));
}

class GpuSceneRenderer final : public SceneRenderer {
public:
    // `owned` is null when `context` belongs to a GpuContexts; `programsOf`, when not null,
    // lends its program cache.
    GpuSceneRenderer(BackendKind kind, std::unique_ptr<gpu::Context> owned, gpu::Context& context,
                     const Scene& scene, const gpu::Renderer* programsOf = nullptr)
        : owned_(std::move(owned)), context_(context),
          renderer_(programsOf ? std::make_unique<gpu::Renderer>(context_, *programsOf)
                               : std::make_unique<gpu::Renderer>(context_)),
          description_(std::string(toString(kind)) + ": " + context_.description()) {
        renderer_->setScene(scene);
    }
    void makeCurrent() const override { context_.makeCurrent(); }
    void draw(const Frame& frame) override { renderer_->drawOffscreen(frame, true); }
    Image readBack(const Frame& frame) override { return renderer_->readOffscreen(frame); }
    std::string description() const override { return description_; }

private:
    std::unique_ptr<gpu::Context> owned_;
    gpu::Context& context_;
    std::unique_ptr<gpu::Renderer> renderer_;
    std::string description_;
};

class CpuSceneRenderer final : public SceneRenderer {
public:
    CpuSceneRenderer(const Scene& scene, const ref::RefOptions& options)
        : scene_(scene), options_(options) {}
    void draw(const Frame& frame) override {
        image_ = ref::renderReference(scene_, frame, options_);
    }
    Image readBack(const Frame&) override { return image_; }
    std::string description() const override {
        const char* precision = options_.precision == ref::RefPrecision::Float  ? "float"
                                : options_.precision == ref::RefPrecision::Half ? "half (mediump)"
                                                                                : "double";
        return std::string("cpu: shadelab's reference pipeline, ") + precision;
    }

private:
    const Scene& scene_;
    ref::RefOptions options_;
    Image image_;
};

class ExactSceneRenderer final : public SceneRenderer {
public:
    ExactSceneRenderer(const Scene& scene, const exact::ExactOptions& options)
        : scene_(scene), options_(options) {
        exact::requireAnalyticSurfaces(scene_);
    }
    void draw(const Frame& frame) override { image_ = exact::renderExact(scene_, frame, options_); }
    Image readBack(const Frame&) override { return image_; }
    std::string description() const override {
        return "exact: ray-cast analytic surfaces in double, " +
               std::to_string(options_.samplesPerAxis) + "x" +
               std::to_string(options_.samplesPerAxis) + " samples per pixel";
    }

private:
    const Scene& scene_;
    exact::ExactOptions options_;
    Image image_;
};

} // namespace

GpuContexts::GpuContexts(bool sharePrograms) : sharePrograms_(sharePrograms) {}
GpuContexts::~GpuContexts() { programs_.clear(); } // their GL objects need their contexts

const gpu::Renderer* GpuContexts::programsOf(BackendKind kind) {
    if (!sharePrograms_) return nullptr;
    auto& renderer = programs_[kind];
    if (!renderer) renderer = std::make_unique<gpu::Renderer>(get(kind));
    return renderer.get();
}

gpu::Context& GpuContexts::get(BackendKind kind) {
    lastUse_[kind] = ++uses_;
    auto& context = contexts_[kind];
    if (!context) context = startContext(kind);
    return *context;
}

void GpuContexts::makeRoomFor(BackendKind kind, const std::function<void(BackendKind)>& closing) {
    const auto held = contexts_.find(kind);
    if (!isEgl(kind) || (held != contexts_.end() && held->second)) return;
    std::vector<BackendKind> others; // the other EGL drivers held
    for (const auto& [backend, context] : contexts_)
        if (context && isEgl(backend)) others.push_back(backend);
    if (others.size() < kMaxEglDrivers) return;
    std::sort(others.begin(), others.end(),
              [&](BackendKind a, BackendKind b) { return lastUse_[a] < lastUse_[b]; });
    others.resize(others.size() - (kMaxEglDrivers - 1)); // all but the last used
    for (BackendKind evicted : others) {
        if (closing) closing(evicted);
        programs_.erase(evicted);
        contexts_.erase(evicted);
    }
}

std::unique_ptr<SceneRenderer> makeSceneRenderer(BackendKind kind, const Scene& scene,
                                                 const BackendOptions& options,
                                                 GpuContexts* shared) {
    switch (kind) {
    case BackendKind::Egl:
    case BackendKind::EglLlvmpipe:
    case BackendKind::EglSoftpipe:
    case BackendKind::EglZink:
    case BackendKind::Osmesa: {
        if (shared)
            return std::make_unique<GpuSceneRenderer>(kind, nullptr, shared->get(kind), scene,
                                                      shared->programsOf(kind));
        auto owned = startContext(kind);
        gpu::Context& context = *owned;
        return std::make_unique<GpuSceneRenderer>(kind, std::move(owned), context, scene);
    }
    case BackendKind::Cpu:
        return std::make_unique<CpuSceneRenderer>(scene, options.reference);
    case BackendKind::Exact:
        return std::make_unique<ExactSceneRenderer>(scene, options.exact);
    }
    return nullptr;
}

} // namespace shadelab::render
