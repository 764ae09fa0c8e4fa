#include "choice/cost_model.h"

#include "core/error.h"

namespace shadelab::choice {
namespace {

constexpr std::array<std::string_view, kSharedTerms> kSharedNames{"frame", "image_pixel", "tile", "overlapped",
                                                                  "pixel", "textured_block"};
constexpr std::array<std::string_view, kSharedTerms> kSharedUnits{
    "ms per frame",         "ms per image pixel", "ms per tile touched", "ms per 4x4 block overlapped",
    "ms per pixel covered", "ms per textured block"};
constexpr std::array<std::string_view, kModeTerms> kModeNames{"draw",       "vertex", "vertex_light", "triangle",
                                                              "rasterised", "block",  "half",         "half_light"};
constexpr std::array<std::string_view, kModeTerms> kModeUnits{
    "ms per draw call",  "ms per vertex",       "ms per vertex x light", "ms per triangle",
    "ms per triangle set up", "ms per 4x4 block", "ms per 4x2 half block", "ms per half x light"};
constexpr std::array<std::string_view, 3 * kModeTerms> kQualifiedNames{
    "flat.draw", "flat.vertex", "flat.vertex_light", "flat.triangle",
    "flat.rasterised", "flat.block", "flat.half", "flat.half_light",
    "gouraud.draw", "gouraud.vertex", "gouraud.vertex_light", "gouraud.triangle",
    "gouraud.rasterised", "gouraud.block", "gouraud.half", "gouraud.half_light",
    "phong.draw", "phong.vertex", "phong.vertex_light", "phong.triangle",
    "phong.rasterised", "phong.block", "phong.half", "phong.half_light",
};

std::size_t modeIndex(ShadingMode mode) { return mode == ShadingMode::Flat ? 0 : mode == ShadingMode::Gouraud ? 1 : 2; }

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
    return index < kCostTerms ? kModeUnits[(index - kSharedTerms) % kModeTerms] : std::string_view{};
}

CostTerms termCounts(const DrawShape& draw) {
    CostTerms n{};
    const DrawWork& w = draw.work;
    const double lights = draw.lights;
    n[termIndex(SharedTerm::Tile)] = w.tiles;
    n[termIndex(SharedTerm::Overlapped)] = w.overlapped;
    n[termIndex(SharedTerm::Pixel)] = w.pixels;
    n[termIndex(SharedTerm::TexturedBlock)] = draw.textured ? w.blocks : 0.0;
    n[termIndex(draw.mode, ModeTerm::Draw)] = w.draws;
    n[termIndex(draw.mode, ModeTerm::Vertex)] = w.vertices;
    n[termIndex(draw.mode, ModeTerm::VertexLight)] = w.vertices * lights;
    n[termIndex(draw.mode, ModeTerm::Triangle)] = w.triangles;
    n[termIndex(draw.mode, ModeTerm::Rasterised)] = w.rasterised;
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
        for (std::size_t i = 0; i < kCostTerms; ++i) n[i] += d[i];
    }
    return n;
}

double CostModel::of(const CostTerms& counts) const {
    double sum = 0.0;
    for (std::size_t i = 0; i < kCostTerms; ++i) sum += ms[i] * counts[i];
    return sum;
}

// Fitted by `shadelab calibrate` (bench/calibrate.cpp) on 2026-12-23, on an AMD EPYC of 2
// hardware threads, llvmpipe with 2 rasteriser threads: egl "OpenGL ES 3.2 Mesa 22.3.6, llvmpipe
// (LLVM 15.0.6, 256 bits)", osmesa "4.5 (Core Profile) Mesa 22.3.6, llvmpipe (...)". Per term,
// in termName's order (docs/auto.md "The cost model" lists them by name). A user's calibration
// (choice/cost_file.h) replaces them where it was fitted for the same driver and thread count.
const CostModel& costModelShipped(std::string_view backend) {
    static const CostModel egl{{
        0.03893, 7.369e-07, 3.018e-05, 8.742e-06, 0, 6.563e-05, 0.005476, 2.262e-05, 1.246e-05, 0, 3.024e-05,
        1.977e-05, 0, 0, 0.00433, 0, 1.495e-05, 5.547e-05, 2.837e-05, 2.137e-05, 0, 0, 0.001277, 0, 1.32e-06,
        4.491e-05, 0, 6.726e-05, 1.851e-05, 3.375e-05}};
    static const CostModel osmesa{{
        0.06848, 5.047e-07, 5.827e-05, 8.127e-06, 0, 5.66e-05, 0.002361, 2.319e-05, 9.728e-06, 0, 3.655e-06,
        1.814e-05, 0, 0, 0.001679, 0, 9.587e-06, 5.559e-05, 1.333e-05, 1.838e-05, 0, 0, 0, 0, 9.48e-05, 0,
        7.108e-06, 2.325e-05, 3.634e-05, 2.8e-05}};
    static const CostModel cpu{{
        0.08678, 3.294e-07, 0, 0, 8.316e-06, 0.0002212, 0, 5.062e-05, 8.299e-06, 0, 7.524e-05, 0, 1.881e-06, 0,
        0.00101, 0, 3.906e-05, 8.439e-05, 4.603e-05, 1.51e-05, 0, 0, 0, 0, 0, 4.999e-05, 0, 0.0001068, 0,
        7.764e-05}};
    if (backend == "egl") return egl;
    if (backend == "osmesa") return osmesa;
    if (backend == "cpu") return cpu;
    throw Error("no cost model for the {} backend (--mode auto draws on egl, osmesa or cpu)", backend);
}

} // namespace shadelab::choice
