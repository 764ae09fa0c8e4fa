#pragma once
// What a drawing costs, for `--mode auto`'s "cheapest" (docs/auto.md): per shading mode, the
// frame time of one draw as a fixed part, a part per triangle and a part per covered pixel,
// fitted to the bench's measured frames on this machine (bench/cost_fit.h fits them; the unit
// test CostModel.* holds the constants below to that fit of docs/trade/bench.json).
#include <cstddef>
#include <string_view>

#include "shading/settings.h"

namespace shadelab::choice {

struct DrawCost {
    double fixedMs = 0.0;       // per draw
    double msPerTriangle = 0.0; // vertex work, setup, binning
    double msPerPixel = 0.0;    // the fragment shader, per covered pixel

    double ms(std::size_t triangles, std::size_t pixels) const {
        return fixedMs + msPerTriangle * static_cast<double>(triangles) + msPerPixel * static_cast<double>(pixels);
    }
};

struct CostModel {
    DrawCost flat, gouraud, phong;

    const DrawCost& of(ShadingMode mode) const {
        return mode == ShadingMode::Flat ? flat : mode == ShadingMode::Gouraud ? gouraud : phong;
    }
    double ms(ShadingMode mode, std::size_t triangles, std::size_t pixels) const {
        return of(mode).ms(triangles, pixels);
    }
};

// The fitted model of a headless backend ("egl", "osmesa" or "cpu"); throws Error for any other.
const CostModel& measuredCostModel(std::string_view backend);

} // namespace shadelab::choice
