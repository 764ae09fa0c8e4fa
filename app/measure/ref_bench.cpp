// Times the reference (double, float, one thread) and llvmpipe on the 64x32 Phong sphere at
// 800x600: build/shadelab-ref-bench gpu. Best of 15 runs each; not a test.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "gpu/platform/context.h"
#include "gpu/renderer.h"
#include "ref/reference_renderer.h"
#include "scene/procedural.h"

using namespace shadelab;

namespace {

template <typename F> double bestOf15Ms(F&& draw) {
    double best = 1e9;
    for (int i = 0; i < 15; ++i) {
        const auto start = std::chrono::steady_clock::now();
        draw();
        const std::chrono::duration<double, std::milli> took =
            std::chrono::steady_clock::now() - start;
        best = std::min(best, took.count());
    }
    return best;
}

} // namespace

int main(int argc, char** argv) {
    Scene scene;
    scene.meshes.push_back(procedural::uvSphere(64, 32));
    scene.instances.push_back({});
    RenderSettings settings;
    settings.mode = ShadingMode::Phong;
    const Frame frame = resolveFrame(scene, settings);

    const Image image = ref::renderReference(scene, frame);
    int covered = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            covered += !(image.at(x, y) == image.at(0, 0));
    std::printf("covered pixels %d\n", covered);
    const auto reference = [&](ref::RefPrecision precision, int threads) {
        return bestOf15Ms([&] { ref::renderReference(scene, frame, {precision, threads}); });
    };
    std::printf("ref double %.2f ms\n", reference(ref::RefPrecision::Double, 0));
    std::printf("ref float  %.2f ms\n", reference(ref::RefPrecision::Float, 0));
    std::printf("ref double 1 thread %.2f ms\n", reference(ref::RefPrecision::Double, 1));

    if (argc > 1 && !std::strcmp(argv[1], "gpu")) {
        auto context = gpu::createHeadlessContext(gpu::Backend::Egl);
        gpu::Renderer renderer(*context);
        renderer.setScene(scene);
        renderer.render(frame); // compiles and uploads
        std::printf("llvmpipe render+readback %.2f ms\n",
                    bestOf15Ms([&] { renderer.render(frame); }));
        // render() leaves its framebuffer bound: draw + glFinish is llvmpipe's drawing alone.
        std::printf("llvmpipe draw+finish %.2f ms\n", bestOf15Ms([&] {
                        renderer.draw(frame);
                        context->gl().Finish();
                    }));
    }
    return 0;
}
