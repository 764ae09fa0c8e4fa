#include "ref/rasterizer.h"

#include <algorithm>
#include <cmath>

namespace shadelab::ref {

template <typename T> std::int64_t snapToSubpixel(T windowCoordinate) {
    // llvmpipe: (v - 0.5) * FIXED_ONE converted with the SSE default, round to nearest even.
    return static_cast<std::int64_t>(
        std::nearbyint((windowCoordinate - T(0.5)) * static_cast<T>(kSubpixelOne)));
}

template <typename T>
std::optional<CoverageSetup> setupCoverage(const T (&xWindow)[3], const T (&yWindow)[3], int width,
                                           int height) {
    std::int64_t x[3], y[3];
    for (int i = 0; i < 3; ++i) {
        // A vertex at w = 0 (only possible on the clip volume's apex) has no window position.
        if (!std::isfinite(xWindow[i]) || !std::isfinite(yWindow[i])) return std::nullopt;
        x[i] = snapToSubpixel(xWindow[i]);
        y[i] = snapToSubpixel(yWindow[i]);
    }
    const std::int64_t area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    if (area == 0) return std::nullopt;
    CoverageSetup setup;
    setup.counterClockwise = area > 0;
    // Edge functions of the counter-clockwise order, positive inside.
    const int order[3] = {0, setup.counterClockwise ? 1 : 2, setup.counterClockwise ? 2 : 1};
    for (int e = 0; e < 3; ++e) {
        const int i = order[e], j = order[(e + 1) % 3];
        const std::int64_t dx = x[j] - x[i], dy = y[j] - y[i];
        // E(p) = dx * (p.y - y_i) - dy * (p.x - x_i); on the edge itself only left edges
        // (going down) and bottom edges (going right) keep the sample.
        const bool keepsTies = dy < 0 || (dy == 0 && dx > 0);
        EdgeFunction& edge = setup.edges[e];
        edge.stepX = -dy * kSubpixelOne;
        edge.stepY = dx * kSubpixelOne;
        edge.atOrigin = -dx * y[i] + dy * x[i] + (keepsTies ? 1 : 0);
    }
    const auto pixelMin = [](std::int64_t v) {
        return static_cast<int>((v + kSubpixelOne - 1) >> kSubpixelBits); // ceil
    };
    const auto pixelMax = [](std::int64_t v) { return static_cast<int>(v >> kSubpixelBits); };
    setup.minX = std::max(0, pixelMin(std::min({x[0], x[1], x[2]})));
    setup.minY = std::max(0, pixelMin(std::min({y[0], y[1], y[2]})));
    setup.maxX = std::min(width - 1, pixelMax(std::max({x[0], x[1], x[2]})));
    setup.maxY = std::min(height - 1, pixelMax(std::max({y[0], y[1], y[2]})));
    if (setup.minX > setup.maxX || setup.minY > setup.maxY) return std::nullopt;
    return setup;
}

template std::int64_t snapToSubpixel<double>(double);
template std::int64_t snapToSubpixel<float>(float);
template std::optional<CoverageSetup> setupCoverage<double>(const double (&)[3],
                                                            const double (&)[3], int, int);
template std::optional<CoverageSetup> setupCoverage<float>(const float (&)[3], const float (&)[3],
                                                           int, int);

} // namespace shadelab::ref
