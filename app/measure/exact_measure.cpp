// The numbers docs/exact.md quotes; prints only, not a test.
//   build/shadelab-exact-measure timing       renderExact's time per image (best of 3 at
//                                             400 x 300, one run at 1920 x 1080)
//   build/shadelab-exact-measure convergence  N x N against 16 x 16, and the reference
// Default framing, transparent background, as tests/exact does.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "exact/exact_renderer.h"
#include "ref/reference_renderer.h"
#include "scene/procedural_scene.h"

using namespace shadelab;

namespace {

Frame framed(const Scene& scene, int width, int height) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    settings.background = vec4(0.0f);
    return resolveFrame(scene, settings);
}

void printDifference(const char* what, const Image& a, const Image& b) {
    double sum = 0.0;
    int worst = 0;
    long overOne = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba8 p = a.at(x, y), q = b.at(x, y);
            const int d[4] = {p.r - q.r, p.g - q.g, p.b - q.b, p.a - q.a};
            int largest = 0;
            for (const int c : d) {
                sum += c * c;
                largest = std::max(largest, std::abs(c));
            }
            worst = std::max(worst, largest);
            overOne += largest > 1 ? 1 : 0;
        }
    const double pixels = static_cast<double>(a.width()) * a.height();
    std::printf("%-34s RMSE %6.3f  max %3d  pixels > 1: %.3f%%\n", what,
                std::sqrt(sum / (4.0 * pixels)), worst,
                100.0 * static_cast<double>(overOne) / pixels);
}

void timing() {
    for (const char* spec : {"sphere:64", "torus:64", "plane:8", "teapot:8"})
        for (const auto& [width, height] : {std::pair{400, 300}, std::pair{1920, 1080}}) {
            const Scene scene = proceduralScene(spec);
            const Frame frame = framed(scene, width, height);
            exact::ExactOptions options; // 4 x 4, every hardware thread
            double best = 1e9;
            const int runs = width > 1000 ? 1 : 3; // the teapot at 1080p takes half a minute
            for (int run = 0; run < runs; ++run) {
                const auto start = std::chrono::steady_clock::now();
                exact::renderExact(scene, frame, options);
                const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
                best = std::min(best, took.count());
            }
            std::printf("%-10s %4dx%-4d 4x4: %.2f s\n", spec, width, height, best);
        }
}

void convergence() {
    for (const char* spec : {"sphere:64", "torus:64", "plane:8", "teapot:16"}) {
        const Scene scene = proceduralScene(spec);
        const Frame frame = framed(scene, 400, 300);
        exact::ExactOptions options;
        options.samplesPerAxis = 16;
        const Image truth = exact::renderExact(scene, frame, options);
        for (const int n : {1, 2, 4, 8}) {
            options.samplesPerAxis = n;
            const std::string what =
                std::string(spec) + " " + std::to_string(n) + "x" + std::to_string(n) + " vs 16x16";
            printDifference(what.c_str(), exact::renderExact(scene, frame, options), truth);
        }
        const std::string what = std::string(spec) + " cpu reference vs 16x16";
        printDifference(what.c_str(), ref::renderReference(scene, frame), truth);
    }
}

} // namespace

int main(int argc, char** argv) {
    const bool all = argc < 2;
    if (all || !std::strcmp(argv[1], "timing")) timing();
    if (all || !std::strcmp(argv[1], "convergence")) convergence();
    return 0;
}
