#pragma once
// What a drawing costs, for `--mode auto`'s "cheapest" (docs/auto.md "The cost model"): a
// frame's time in milliseconds as a sum of terms, each a coefficient times a count the draws
// ask of the rasteriser (choice/draw_work.h): per frame and per image pixel (clearing, writing
// back), per 64 x 64 tile a triangle touches and 4 x 4 block it overlaps, per covered pixel and per textured 4 x 4 block,
// shared by the modes; and per mode the draw call, the vertices (and vertices x lights: Gouraud
// lights in the vertex shader), the triangles assembled, those set up, and the 4 x 4 blocks the
// fragment shader runs on and their 4 x 2 halves it steps through (and halves x lights: Phong
// lights there). `shadelab calibrate`
// measures and fits them on the user's machine (bench/calibrate.h); choice/cost_file.h finds
// the fitted file, and the shipped defaults (costModelShipped) hold where there is none.
#include <array>
#include <cstddef>
#include <string_view>

#include "choice/draw_work.h"
#include "shading/settings.h"

namespace shadelab::choice {

enum class SharedTerm : std::size_t { Frame, ImagePixel, Tile, Overlapped, Pixel, TexturedBlock, Count };
enum class ModeTerm : std::size_t { Draw, Vertex, VertexLight, Triangle, Rasterised, Block, Half, HalfLight, Count };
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
