// shadelab's speed measurements (Google Benchmark). Speed lives here, never in a timed test.
//   build/shadelab-benchmarks                       all of them
//   build/shadelab-benchmarks --benchmark_filter=Png  one family
// The machine is noisy: read medians (--benchmark_repetitions=N reports them) and ratios from
// one run.
#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>

#include "choice/auto_choice.h"
#include "core/image_io.h"
#include "gpu/renderer.h"
#include "ref/reference_renderer.h"
#include "scene/procedural.h"
#include "scene/procedural_scene.h"
#include "shading/frame.h"

namespace shadelab {
namespace {

Scene sphereScene(int segments, int rings) {
    Scene scene;
    Material material;
    material.baseColorFactor = vec4(0.9f, 0.45f, 0.2f, 1.0f);
    scene.materials.push_back(material);
    Mesh mesh = procedural::uvSphere(segments, rings);
    mesh.material = 0;
    scene.meshes.push_back(std::move(mesh));
    scene.instances.push_back({0, dmat4(1.0)});
    return scene;
}

// One warm GPU frame: draw + glReadPixels + row flip (what `render` pays per image once the
// context exists and the shaders are compiled).
void GpuFrame(benchmark::State& state, gpu::Backend backend, ShadingMode mode) {
    const Scene scene =
        sphereScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2);
    RenderSettings settings;
    settings.mode = mode;
    const Frame frame = resolveFrame(scene, settings);
    auto context = gpu::createHeadlessContext(backend);
    gpu::Renderer renderer(*context);
    renderer.setScene(scene);
    renderer.render(frame); // warm-up: compile, upload
    for (auto _ : state)
        benchmark::DoNotOptimize(renderer.render(frame));
    state.counters["triangles"] = static_cast<double>(scene.triangleCount());
}
BENCHMARK_CAPTURE(GpuFrame, egl_flat, gpu::Backend::Egl, ShadingMode::Flat)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(GpuFrame, egl_gouraud, gpu::Backend::Egl, ShadingMode::Gouraud)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(GpuFrame, egl_phong, gpu::Backend::Egl, ShadingMode::Phong)
    ->Arg(64)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond);
#ifdef SHADELAB_HAVE_OSMESA
BENCHMARK_CAPTURE(GpuFrame, osmesa_phong, gpu::Backend::Osmesa, ShadingMode::Phong)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond);
#endif

// The CPU reference on the same scenes as GpuFrame (issue 3's aim: double within 2x of
// llvmpipe). Arg: segments around the sphere.
void ReferenceFrame(benchmark::State& state, ref::RefPrecision precision, ShadingMode mode) {
    const Scene scene =
        sphereScene(static_cast<int>(state.range(0)), static_cast<int>(state.range(0)) / 2);
    RenderSettings settings;
    settings.mode = mode;
    const Frame frame = resolveFrame(scene, settings);
    ref::RefOptions options;
    options.precision = precision;
    ref::renderReference(scene, frame, options); // warm-up
    for (auto _ : state)
        benchmark::DoNotOptimize(ref::renderReference(scene, frame, options));
    state.counters["triangles"] = static_cast<double>(scene.triangleCount());
}
BENCHMARK_CAPTURE(ReferenceFrame, double_flat, ref::RefPrecision::Double, ShadingMode::Flat)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReferenceFrame, double_gouraud, ref::RefPrecision::Double, ShadingMode::Gouraud)
    ->Arg(64)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReferenceFrame, double_phong, ref::RefPrecision::Double, ShadingMode::Phong)
    ->Arg(64)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(ReferenceFrame, float_phong, ref::RefPrecision::Float, ShadingMode::Phong)
    ->Arg(64)
    ->Arg(512)
    ->Unit(benchmark::kMillisecond);

// --mode auto's prediction (choice::predictDrawings, nothing drawn) at E = 2, against the
// warm Phong frame of the same scene and size (issue 20's goal: under 10% of it for the bench's
// largest mesh). Args: the procedural spec's tessellation, the width (height 3/4 or 9/16).
void Predict(benchmark::State& state, const char* shape) {
    const Scene scene = proceduralScene(fmt::format("{}:{}", shape, state.range(0)));
    RenderSettings settings;
    settings.width = static_cast<int>(state.range(1));
    settings.height = settings.width == 1920 ? 1080 : settings.width * 3 / 4;
    const Frame frame = resolveFrame(scene, settings);
    const choice::CostModel& cost = choice::costModelShipped("egl");
    choice::AutoDecision decision;
    for (auto _ : state)
        benchmark::DoNotOptimize(decision = choice::predictDrawings(scene, frame, 2, cost));
    state.counters["triangles"] = static_cast<double>(scene.triangleCount());
    state.SetLabel(decision.mix());
}
BENCHMARK_CAPTURE(Predict, sphere, "sphere")
    ->Args({16, 800})
    ->Args({16, 1920})
    ->Args({1024, 800})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Predict, torus, "torus")
    ->Args({64, 1920})
    ->Args({1024, 800})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(Predict, teapot, "teapot")->Args({8, 1920})->Unit(benchmark::kMillisecond);

void PhongFrameOf(benchmark::State& state, const char* shape) {
    const Scene scene = proceduralScene(fmt::format("{}:{}", shape, state.range(0)));
    RenderSettings settings;
    settings.width = static_cast<int>(state.range(1));
    settings.height = settings.width == 1920 ? 1080 : settings.width * 3 / 4;
    settings.mode = ShadingMode::Phong;
    const Frame frame = resolveFrame(scene, settings);
    auto context = gpu::createHeadlessContext(gpu::Backend::Egl);
    gpu::Renderer renderer(*context);
    renderer.setScene(scene);
    renderer.render(frame);
    for (auto _ : state)
        renderer.drawOffscreen(frame, true);
    state.counters["triangles"] = static_cast<double>(scene.triangleCount());
}
BENCHMARK_CAPTURE(PhongFrameOf, sphere, "sphere")->Args({1024, 800})->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PhongFrameOf, torus, "torus")->Args({1024, 800})->Unit(benchmark::kMillisecond);

// Encoding one 1920x1080 render as PNG: OpenImageIO's writer with its default settings and
// with zlib level 1, against encodePng (libpng, level 1, no row filters: what writePng writes).
Image benchmarkFrame() {
    const Scene scene = sphereScene(64, 32);
    RenderSettings settings;
    settings.width = 1920;
    settings.height = 1080;
    auto context = gpu::createHeadlessContext(gpu::Backend::Egl);
    gpu::Renderer renderer(*context);
    renderer.setScene(scene);
    return renderer.render(resolveFrame(scene, settings));
}

void PngEncodeOiio(benchmark::State& state, int level) {
    const Image image = benchmarkFrame();
    for (auto _ : state) {
        std::vector<unsigned char> bytes;
        OIIO::Filesystem::IOVecOutput memory(bytes);
        auto output = OIIO::ImageOutput::create("png");
        OIIO::ImageSpec spec(image.width(), image.height(), 4, OIIO::TypeDesc::UINT8);
        if (level >= 0) spec.attribute("png:compressionLevel", level);
        output->set_ioproxy(&memory);
        output->open("memory.png", spec);
        output->write_image(OIIO::TypeDesc::UINT8, image.data());
        output->close();
        benchmark::DoNotOptimize(bytes.data());
    }
}
BENCHMARK_CAPTURE(PngEncodeOiio, oiio_default, -1)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(PngEncodeOiio, oiio_level1, 1)->Unit(benchmark::kMillisecond);

void PngEncodeAsWritePng(benchmark::State& state) {
    const Image image = benchmarkFrame();
    for (auto _ : state) {
        const std::vector<std::uint8_t> bytes = encodePng(image, "benchmark");
        benchmark::DoNotOptimize(bytes.data());
    }
}
BENCHMARK(PngEncodeAsWritePng)->Unit(benchmark::kMillisecond);

} // namespace
} // namespace shadelab

BENCHMARK_MAIN();
