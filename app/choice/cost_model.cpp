#include "choice/cost_model.h"

#include "core/error.h"

namespace shadelab::choice {
namespace {

constexpr std::array<std::string_view, kSharedTerms> kSharedNames{
    "frame", "image_pixel", "triangle", "rasterised",
    "tile",  "overlapped",  "pixel",    "textured_block"};
constexpr std::array<std::string_view, kSharedTerms> kSharedUnits{
    "ms per frame",           "ms per image pixel",   "ms per triangle",
    "ms per triangle set up", "ms per tile touched",  "ms per 4x4 block overlapped",
    "ms per pixel covered",   "ms per textured block"};
constexpr std::array<std::string_view, kModeTerms> kModeUnits{
    "ms per draw call", "ms per vertex",         "ms per vertex x light",
    "ms per 4x4 block", "ms per 4x2 half block", "ms per half x light"};
constexpr std::array<std::string_view, 3 * kModeTerms> kQualifiedNames{
    "flat.draw",     "flat.vertex",    "flat.vertex_light",
    "flat.block",    "flat.half",      "flat.half_light",
    "gouraud.draw",  "gouraud.vertex", "gouraud.vertex_light",
    "gouraud.block", "gouraud.half",   "gouraud.half_light",
    "phong.draw",    "phong.vertex",   "phong.vertex_light",
    "phong.block",   "phong.half",     "phong.half_light",
};

std::size_t modeIndex(ShadingMode mode) {
    return mode == ShadingMode::Flat ? 0 : mode == ShadingMode::Gouraud ? 1 : 2;
}

} // namespace

std::size_t termIndex(SharedTerm term) { return static_cast<std::size_t>(term); }
std::size_t termIndex(ShadingMode mode, ModeTerm term) {
    return kSharedTerms + kModeTerms * modeIndex(mode) + static_cast<std::size_t>(term);
}

std::string_view termName(std::size_t index) {
    if (index < kSharedTerms) return kSharedNames[index];
    return index < kCostTerms ? kQualifiedNames[index - kSharedTerms] : std::string_view{};
}

std::string_view termUnit(std::size_t index) {
    if (index < kSharedTerms) return kSharedUnits[index];
    return index < kCostTerms ? kModeUnits[(index - kSharedTerms) % kModeTerms]
                              : std::string_view{};
}

CostTerms termCounts(const DrawShape& draw) {
    CostTerms n{};
    const DrawWork& w = draw.work;
    const double lights = draw.lights;
    n[termIndex(SharedTerm::Triangle)] = w.triangles;
    n[termIndex(SharedTerm::Rasterised)] = w.rasterised;
    n[termIndex(SharedTerm::Tile)] = w.tiles;
    n[termIndex(SharedTerm::Overlapped)] = w.overlapped;
    n[termIndex(SharedTerm::Pixel)] = w.pixels;
    n[termIndex(SharedTerm::TexturedBlock)] = draw.textured ? w.blocks : 0.0;
    n[termIndex(draw.mode, ModeTerm::Draw)] = w.draws;
    n[termIndex(draw.mode, ModeTerm::Vertex)] = w.vertices;
    n[termIndex(draw.mode, ModeTerm::VertexLight)] = w.vertices * lights;
    n[termIndex(draw.mode, ModeTerm::Block)] = w.blocks;
    n[termIndex(draw.mode, ModeTerm::Half)] = w.halves;
    n[termIndex(draw.mode, ModeTerm::HalfLight)] = w.halves * lights;
    return n;
}

CostTerms termCounts(const FrameWork& frame) {
    CostTerms n{};
    n[termIndex(SharedTerm::Frame)] = 1.0;
    n[termIndex(SharedTerm::ImagePixel)] = frame.imagePixels;
    for (const DrawShape& draw : frame.draws) {
        const CostTerms d = termCounts(draw);
        for (std::size_t i = 0; i < kCostTerms; ++i)
            n[i] += d[i];
    }
    return n;
}

double CostModel::of(const CostTerms& counts) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < kCostTerms; ++i)
        sum += ms[i] * counts[i];
    return sum;
}

// Fitted by `shadelab calibrate` (bench/calibrate.cpp) on 2026-12-24, on an AMD EPYC of 2
// hardware threads, llvmpipe with 2 rasteriser threads: egl "OpenGL ES 3.2 Mesa 22.3.6, llvmpipe
// (LLVM 15.0.6, 256 bits)", osmesa "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)". Per term,
// in termName's order (docs/auto.md "The cost model" lists them by name). A user's calibration
// (choice/cost_file.h) replaces them where it was fitted for the same driver and thread count.
const CostModel& costModelShipped(std::string_view backend) {
    static const CostModel egl{{0.05804,   4.441e-07, 1.443e-05, 5.748e-05, 5.393e-05, 7.051e-06,
                                0,         5.721e-05, 0.002211,  8.711e-06, 9.4e-06,   1.716e-05,
                                0,         0,         0.001618,  8.55e-07,  1.664e-05, 1.892e-05,
                                0,         0,         0.00114,   0,         0,         4.655e-05,
                                2.028e-05, 2.796e-05}};
    static const CostModel osmesa{{0.0546,    4.547e-07, 2.144e-05, 5.131e-05, 5.211e-05, 7.103e-06,
                                   0,         5.564e-05, 0.002012,  7.204e-06, 9.574e-06, 1.719e-05,
                                   0,         0,         0.001512,  0,         1.459e-05, 1.896e-05,
                                   0,         0,         0.001402,  0,         0,         3.586e-05,
                                   2.622e-05, 2.795e-05}};
    // Fitted by `shadelab calibrate --backends egl:softpipe,egl:zink` (session 18, this
    // 2-core machine, Mesa 22.3.6): softpipe shades per pixel in an interpreter on one thread,
    // so Phong's per-pixel lights dominate; zink runs on lavapipe, llvmpipe under Vulkan.
    static const CostModel softpipe{
        {0,         2.434e-06, 0, 0,         0,         2.865e-07, 1.048e-05, 0.001417,  0.0004619,
         0.0005784, 0.0003789, 0, 0.0001889, 2.142e-06, 0.002689,  0.0004562, 0.0004024, 6.808e-05,
         0.0001605, 0,         0, 0.0002751, 0,         0.0002373, 0,         0.002844}};
    static const CostModel zink{{0.1691,    4.968e-07, 8.438e-06, 0.0001078, 0,         7.509e-06,
                                 5.153e-07, 5.758e-05, 0.00425,   7.025e-06, 1.114e-05, 1.705e-05,
                                 0,         0,         0.004188,  5.031e-06, 1.811e-05, 1.893e-05,
                                 0,         0,         0.004111,  0,         2.477e-05, 2.741e-05,
                                 0,         2.872e-05}};
    static const CostModel cpu{
        {0.06841,   3.52e-07,  4.539e-05, 1.327e-05, 0, 0,         8.233e-06, 0.0002197, 0,
         3.863e-05, 8.406e-06, 0,         2.453e-06, 0, 0,         9.553e-05, 3.723e-05, 1.609e-05,
         0,         0,         0,         0,         0, 0.0001037, 0,         7.665e-05}};
    if (backend == "egl" || backend == "egl:llvmpipe") return egl;
    if (backend == "egl:softpipe") return softpipe;
    if (backend == "egl:zink") return zink;
    if (backend == "osmesa") return osmesa;
    if (backend == "cpu") return cpu;
    throw Error("no cost model for the {} backend (--mode auto draws on egl, egl:llvmpipe, "
                "egl:softpipe, egl:zink, osmesa or cpu)",
                backend);
}

} // namespace shadelab::choice
