#pragma once
// What a drawing costs, for `--mode auto`'s "cheapest" (docs/auto.md "The cost model"): a
// frame's time in milliseconds as a sum of terms, each a coefficient times a count the draws
// ask of the rasteriser (choice/draw_work.h). Shared by the modes: per frame and per image
// pixel (clearing, writing back), per triangle assembled and per triangle set up, per 64 x 64
// tile and 4 x 4 block a triangle touches, per covered pixel and per textured block. Per mode:
// the draw call, the vertices (and vertices x lights: Gouraud lights in the vertex shader),
// the 4 x 4 blocks the fragment shader runs on and the 4 x 2 halves it steps through (and
// halves x lights: Phong lights there). `shadelab calibrate` measures and fits them on the
// user's machine (bench/calibrate.h); choice/cost_file.h finds the fitted file, and the shipped
// defaults (costModelShipped) hold where there is none. (Triangles are shared: fitted per mode
// they traded against each other and the vertices, the modes' sums unchanged, so that a
// comparison of modes at counts no cell had turned on the split.)
#include <array>
#include <cstddef>
#include <string_view>

#include "choice/draw_work.h"
#include "shading/settings.h"

namespace shadelab::choice {

enum class SharedTerm : std::size_t {
    Frame,
    ImagePixel,
    Triangle,
    Rasterised,
    Tile,
    Overlapped,
    Pixel,
    TexturedBlock,
    Count
};
enum class ModeTerm : std::size_t { Draw, Vertex, VertexLight, Block, Half, HalfLight, Count };
inline constexpr std::size_t kSharedTerms = static_cast<std::size_t>(SharedTerm::Count);
inline constexpr std::size_t kModeTerms = static_cast<std::size_t>(ModeTerm::Count);
inline constexpr std::size_t kCostTerms = kSharedTerms + 3 * kModeTerms;

std::size_t termIndex(SharedTerm term);
std::size_t termIndex(ShadingMode mode, ModeTerm term);
// "frame", "image_pixel", ..., "phong.block_light": the names in the cost-model file.
std::string_view termName(std::size_t index);
// What one of the term counts is, for the calibration's table: "ms per frame", "ms per vertex".
std::string_view termUnit(std::size_t index);

using CostTerms = std::array<double, kCostTerms>;

// The counts a frame (or one draw: frame parts 0) gives the terms.
CostTerms termCounts(const DrawShape& draw);
CostTerms termCounts(const FrameWork& frame);

struct CostModel {
    CostTerms ms{}; // milliseconds per count of each term, all >= 0

    double of(const CostTerms& counts) const;
    // One draw's part of a frame (what auto compares between drawings of a primitive).
    double drawMs(const DrawShape& draw) const { return of(termCounts(draw)); }
    double frameMs(const FrameWork& frame) const { return of(termCounts(frame)); }
    double coefficient(SharedTerm term) const { return ms[termIndex(term)]; }
    double coefficient(ShadingMode mode, ModeTerm term) const { return ms[termIndex(mode, term)]; }
};

// The model shipped with shadelab for a headless backend ("egl", "osmesa" or "cpu"), fitted by
// `shadelab calibrate` on the machine named in cost_model.cpp; throws Error for any other.
const CostModel& costModelShipped(std::string_view backend);

} // namespace shadelab::choice
