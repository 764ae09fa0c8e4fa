#include "bench/cost_fit.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "core/error.h"

namespace shadelab::bench {
namespace {

struct Sample {
    std::array<double, 3> x; // 1, triangles, pixels
    double ms;
};

// Weighted least squares over the coefficients `free` marks (the others held at 0), by the
// normal equations (3 unknowns at most). Empty when they are singular.
std::optional<std::array<double, 3>> solve(const std::vector<Sample>& samples, std::array<bool, 3> free) {
    std::array<std::array<double, 4>, 3> m{};
    for (const Sample& s : samples) {
        const double w = 1.0 / (s.ms * s.ms); // relative error
        for (int i = 0; i < 3; ++i) {
            for (int j = 0; j < 3; ++j) m[i][j] += w * s.x[i] * s.x[j];
            m[i][3] += w * s.x[i] * s.ms;
        }
    }
    for (int i = 0; i < 3; ++i)
        if (!free[i]) { // the equation x_i = 0
            m[i] = {0.0, 0.0, 0.0, 0.0};
            m[i][i] = 1.0;
            for (int k = 0; k < 3; ++k)
                if (k != i) m[k][i] = 0.0;
        }
    // Scale each column so the pivots compare (triangles and pixels run to millions).
    std::array<double, 3> scale{};
    for (int j = 0; j < 3; ++j) {
        scale[j] = std::max({std::abs(m[0][j]), std::abs(m[1][j]), std::abs(m[2][j])});
        if (scale[j] == 0.0) return std::nullopt;
        for (int i = 0; i < 3; ++i) m[i][j] /= scale[j];
    }
    for (int c = 0; c < 3; ++c) {
        int pivot = c;
        for (int r = c + 1; r < 3; ++r)
            if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
        if (std::abs(m[pivot][c]) < 1e-12) return std::nullopt;
        std::swap(m[c], m[pivot]);
        for (int r = 0; r < 3; ++r)
            if (r != c) {
                const double f = m[r][c] / m[c][c];
                for (int j = c; j < 4; ++j) m[r][j] -= f * m[c][j];
            }
    }
    std::array<double, 3> x{};
    for (int i = 0; i < 3; ++i) x[i] = m[i][3] / m[i][i] / scale[i];
    return x;
}

double weightedResidual(const std::vector<Sample>& samples, const std::array<double, 3>& c) {
    double sum = 0.0;
    for (const Sample& s : samples) {
        const double r = (c[0] + c[1] * s.x[1] + c[2] * s.x[2] - s.ms) / s.ms;
        sum += r * r;
    }
    return sum;
}

} // namespace

CostFit fitDrawCost(const BenchResults& results, render::BackendKind backend, ShadingMode mode) {
    std::vector<Sample> samples;
    for (const BenchRow& row : results.rows) {
        const BenchCell& c = row.cell;
        if (c.backend != backend || c.mode != mode || c.precision != Precision::Highp ||
            c.interpolation != Interpolation::Perspective || c.lights != 1 || !(row.timing.medianMs > 0.0))
            continue;
        samples.push_back({{1.0, static_cast<double>(row.triangles), static_cast<double>(row.coveredPixels)},
                           row.timing.medianMs});
    }
    if (samples.size() < 3)
        throw Error("fitting the cost of {} on {}: {} one-light highp perspective cells, at least 3 needed",
                    toString(mode), render::toString(backend), samples.size());
    // The best fit with every coefficient >= 0: of the subsets of free coefficients, the one
    // with the least residual whose solution has no negative coefficient (7 subsets).
    std::array<double, 3> best{};
    double bestResidual = std::numeric_limits<double>::infinity();
    for (int mask = 1; mask < 8; ++mask) {
        const std::array<bool, 3> free{(mask & 1) != 0, (mask & 2) != 0, (mask & 4) != 0};
        const auto c = solve(samples, free);
        if (!c || (*c)[0] < 0.0 || (*c)[1] < 0.0 || (*c)[2] < 0.0) continue;
        const double residual = weightedResidual(samples, *c);
        if (residual < bestResidual) {
            bestResidual = residual;
            best = *c;
        }
    }
    if (!std::isfinite(bestResidual))
        throw Error("fitting the cost of {} on {}: no fit with non-negative coefficients", toString(mode),
                    render::toString(backend));
    CostFit fit;
    fit.cost = {best[0], best[1], best[2]};
    fit.cells = samples.size();
    std::vector<double> relative;
    for (const Sample& s : samples)
        relative.push_back(std::abs(fit.cost.ms(static_cast<std::size_t>(s.x[1]), static_cast<std::size_t>(s.x[2])) - s.ms) / s.ms);
    std::sort(relative.begin(), relative.end());
    const std::size_t n = relative.size();
    fit.medianRelativeError = n % 2 ? relative[n / 2] : 0.5 * (relative[n / 2 - 1] + relative[n / 2]);
    fit.largestRelativeError = relative.back();
    return fit;
}

CostModelFit fitCostModel(const BenchResults& results, render::BackendKind backend) {
    CostModelFit fit;
    fit.flat = fitDrawCost(results, backend, ShadingMode::Flat);
    fit.gouraud = fitDrawCost(results, backend, ShadingMode::Gouraud);
    fit.phong = fitDrawCost(results, backend, ShadingMode::Phong);
    fit.model = {fit.flat.cost, fit.gouraud.cost, fit.phong.cost};
    return fit;
}

} // namespace shadelab::bench
