#include "render/draw_scene.h"

namespace shadelab::render {

choice::DrawScene drawSceneOn(BackendKind backend, const BackendOptions& options,
                              GpuContexts& contexts) {
    return [backend, options, &contexts](const Scene& scene, const Frame& frame) {
        return makeSceneRenderer(backend, scene, options, &contexts)->render(frame);
    };
}

} // namespace shadelab::render
