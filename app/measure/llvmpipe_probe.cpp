// Probes llvmpipe's rasterization and output conversion through the GPU renderer, to establish
// the facts the CPU reference matches (docs/reference.md). Prints what it measures; asserts
// nothing. Run: build/shadelab-llvmpipe-probe
#include <cmath>
#include <cstdio>
#include <string>

#include <fmt/format.h>

#include "gpu/platform/context.h"
#include "gpu/renderer.h"
#include "scene/scene.h"
#include "shading/frame.h"

using namespace shadelab;

namespace {

// A frame whose model space is normalized device space (identity matrices) and whose colour
// is ambient x baseColorFactor: one light with no diffuse or specular.
Frame ndcFrame(int width, int height, vec3 color) {
    Frame frame;
    frame.width = width;
    frame.height = height;
    frame.mode = ShadingMode::Flat;
    frame.ambient = color;
    LightEye light;
    light.position = vec4(0.0f, 0.0f, 1.0f, 0.0f);
    light.diffuse = vec3(0.0f);
    light.specular = vec3(0.0f);
    frame.lights.push_back(light);
    frame.background = vec4(0.0f, 0.0f, 0.0f, 1.0f);
    return frame;
}

// Window coordinates (GL, y up) to NDC for a frame of the given size.
vec3 ndc(double xw, double yw, int width, int height) {
    return vec3(static_cast<float>(2.0 * xw / width - 1.0),
                static_cast<float>(2.0 * yw / height - 1.0), -0.5f);
}

Scene quadScene(double x0, double y0, double x1, double y1, int width, int height) {
    Scene scene;
    Mesh mesh;
    mesh.positions = {ndc(x0, y0, width, height), ndc(x1, y0, width, height),
                      ndc(x1, y1, width, height), ndc(x0, y1, width, height)};
    mesh.indices = {0, 1, 2, 0, 2, 3};
    scene.meshes.push_back(mesh);
    scene.instances.push_back({});
    return scene;
}

void printCoverage(const Image& image, const char* title) {
    std::printf("%s (image rows top to bottom; GL y = height-1-row)\n", title);
    for (int y = 0; y < image.height(); ++y) {
        std::string row;
        for (int x = 0; x < image.width(); ++x)
            row += image.at(x, y).r ? '#' : '.';
        std::printf("  %s\n", row.c_str());
    }
}

} // namespace

int main() {
    auto context = gpu::createHeadlessContext(gpu::Backend::Egl);
    std::printf("%s\n", context->description().c_str());
    GLint subpixelBits = 0;
    context->gl().GetIntegerv(GL_SUBPIXEL_BITS, &subpixelBits);
    std::printf("GL_SUBPIXEL_BITS %d\n", subpixelBits);
    gpu::Renderer renderer(*context);

    // Fill rule: a square with edges exactly on pixel centres 2.5 and 5.5.
    {
        const int n = 8;
        Scene scene = quadScene(2.5, 2.5, 5.5, 5.5, n, n);
        renderer.setScene(scene);
        printCoverage(renderer.render(ndcFrame(n, n, vec3(1.0f))),
                      "square x,y in [2.5, 5.5] window");
    }
    // Sub-pixel snapping: move the left edge right of the centre 2.5 by d.
    for (double d : {1.0 / 1024, 1.0 / 512 - 1e-4, 1.0 / 512 + 1e-4, 1.0 / 256, 1.0 / 32}) {
        const int n = 8;
        Scene scene = quadScene(2.5 + d, 2.5, 5.5, 5.5, n, n);
        renderer.setScene(scene);
        Image image = renderer.render(ndcFrame(n, n, vec3(1.0f)));
        std::printf("left edge at 2.5 + %.6f: pixel column 2 %s\n", d,
                    image.at(2, 4).r ? "covered" : "not covered");
    }
    // Float -> unorm8: constant colours just below, on and just above k + 0.5.
    {
        Scene scene = quadScene(0.0, 0.0, 4.0, 4.0, 4, 4);
        renderer.setScene(scene);
        // Hypotheses: round half up of the exact product, or round half to even of the float
        // product fl(x * 255.0f) (what the reference does).
        int matchesHalfUp = 0, matchesFloatHalfEven = 0;
        std::string cases;
        for (int k = 0; k < 255; ++k) {
            const float tie = static_cast<float>((k + 0.5) / 255.0);
            const float below = std::nextafter(tie, 0.0f), above = std::nextafter(tie, 1.0f);
            const Image image = renderer.render(ndcFrame(4, 4, vec3(below, tie, above)));
            const Rgba8 p = image.at(1, 1);
            const double exact = static_cast<double>(tie) * 255.0;
            const int halfUp = static_cast<int>(std::floor(exact + 0.5));
            const int floatHalfEven = static_cast<int>(std::nearbyint(tie * 255.0f));
            matchesHalfUp += p.g == halfUp;
            matchesFloatHalfEven += p.g == floatHalfEven;
            if (k < 4 || k == 126 || k == 127 || k == 129)
                cases += fmt::format("  k {:3}: below {:3}, tie {:3} (exact product {:.9f}), "
                                     "above {:3}\n",
                                     k, p.r, p.g, exact, p.b);
        }
        std::printf("unorm8 of the float nearest (k + 0.5) / 255, k = 0..254: %d match round "
                    "half up of the exact product, %d round half to even of fl(x * 255)\n%s",
                    matchesHalfUp, matchesFloatHalfEven, cases.c_str());
    }
    return 0;
}
