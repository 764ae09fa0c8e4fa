#include "cli/backends.h"

#include "gpu/renderer.h"

namespace shadelab::cli {
namespace {

class GpuSceneRenderer final : public SceneRenderer {
public:
    GpuSceneRenderer(gpu::Backend backend, const Scene& scene)
        : context_(gpu::createHeadlessContext(backend)), renderer_(*context_),
          description_(std::string(context_->backendName()) + ": " + context_->description()) {
        renderer_.setScene(scene);
    }
    // `compare --backend egl --against osmesa` holds two contexts: render() makes its own
    // current (gpu/renderer.h).
    Image render(const Frame& frame) override { return renderer_.render(frame); }
    std::string description() const override { return description_; }

private:
    std::unique_ptr<gpu::Context> context_;
    gpu::Renderer renderer_;
    std::string description_;
};

class CpuSceneRenderer final : public SceneRenderer {
public:
    CpuSceneRenderer(const Scene& scene, const ref::RefOptions& options)
        : scene_(scene), options_(options) {}
    Image render(const Frame& frame) override { return ref::renderReference(scene_, frame, options_); }
    std::string description() const override {
        const char* precision = options_.precision == ref::RefPrecision::Float  ? "float"
                                : options_.precision == ref::RefPrecision::Half ? "half (mediump)"
                                                                                : "double";
        return std::string("cpu: shadelab's reference pipeline, ") + precision;
    }

private:
    const Scene& scene_;
    ref::RefOptions options_;
};

class ExactSceneRenderer final : public SceneRenderer {
public:
    ExactSceneRenderer(const Scene& scene, const exact::ExactOptions& options)
        : scene_(scene), options_(options) {
        exact::requireAnalyticSurfaces(scene_);
    }
    Image render(const Frame& frame) override { return exact::renderExact(scene_, frame, options_); }
    std::string description() const override {
        return "exact: ray-cast analytic surfaces in double, " +
               std::to_string(options_.samplesPerAxis) + "x" +
               std::to_string(options_.samplesPerAxis) + " samples per pixel";
    }

private:
    const Scene& scene_;
    exact::ExactOptions options_;
};

} // namespace

BackendKind parseBackend(const std::string& name) {
    if (name == "osmesa") return BackendKind::Osmesa;
    if (name == "cpu") return BackendKind::Cpu;
    if (name == "exact") return BackendKind::Exact;
    return BackendKind::Egl;
}

const char* toString(BackendKind kind) {
    switch (kind) {
    case BackendKind::Egl: return "egl";
    case BackendKind::Osmesa: return "osmesa";
    case BackendKind::Cpu: return "cpu";
    case BackendKind::Exact: return "exact";
    }
    return "?";
}

std::unique_ptr<SceneRenderer> makeSceneRenderer(BackendKind kind, const Scene& scene,
                                                 const BackendOptions& options) {
    switch (kind) {
    case BackendKind::Egl: return std::make_unique<GpuSceneRenderer>(gpu::Backend::Egl, scene);
    case BackendKind::Osmesa: return std::make_unique<GpuSceneRenderer>(gpu::Backend::Osmesa, scene);
    case BackendKind::Cpu: return std::make_unique<CpuSceneRenderer>(scene, options.reference);
    case BackendKind::Exact: return std::make_unique<ExactSceneRenderer>(scene, options.exact);
    }
    return nullptr;
}

} // namespace shadelab::cli
