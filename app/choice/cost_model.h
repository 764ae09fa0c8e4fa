#pragma once
// What a drawing costs, for `--mode auto`'s "cheapest" (docs/auto.md): a frame's time as a
// fixed part (clear, finish: the same whatever is drawn) plus, per draw, a part per triangle
// and a part per covered pixel that depend on the shading mode. Fitted to the bench's measured
// frames on this machine (bench/cost_fit.h fits them; the unit test CostModel.* holds the
// constants of measuredCostModel to that fit of docs/trade/cost-model.json). Auto compares the
// drawings of one primitive, so only the per-draw parts decide.
#include <cstddef>
#include <string_view>

#include "shading/settings.h"

namespace shadelab::choice {

struct DrawCost {
    double msPerTriangle = 0.0; // vertex work, setup, binning
    double msPerPixel = 0.0;    // the fragment shader, per covered pixel

    double ms(std::size_t triangles, std::size_t pixels) const {
        return msPerTriangle * static_cast<double>(triangles) + msPerPixel * static_cast<double>(pixels);
    }
};

struct CostModel {
    double frameMs = 0.0; // per frame, whatever is drawn
    DrawCost flat, gouraud, phong;

    const DrawCost& of(ShadingMode mode) const {
        return mode == ShadingMode::Flat ? flat : mode == ShadingMode::Gouraud ? gouraud : phong;
    }
    // One draw's part of a frame.
    double ms(ShadingMode mode, std::size_t triangles, std::size_t pixels) const {
        return of(mode).ms(triangles, pixels);
    }
};

// The fitted model of a headless backend ("egl", "osmesa" or "cpu"); throws Error for any other.
const CostModel& measuredCostModel(std::string_view backend);

} // namespace shadelab::choice
