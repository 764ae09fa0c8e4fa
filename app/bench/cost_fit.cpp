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

// The unknowns: the frame's part, then per mode (flat, Gouraud, Phong) per triangle and per pixel.
constexpr int kUnknowns = 7;
using Vector = std::array<double, kUnknowns>;

struct Sample {
    Vector x;
    double ms;
    ShadingMode mode;
};

int modeIndex(ShadingMode mode) { return mode == ShadingMode::Flat ? 0 : mode == ShadingMode::Gouraud ? 1 : 2; }

// Weighted least squares (weights 1 / ms^2: the relative error) over the unknowns `free` marks,
// the others held at 0, by the normal equations with scaled columns and partial pivoting.
std::optional<Vector> solve(const std::vector<Sample>& samples, unsigned free) {
    std::array<std::array<double, kUnknowns + 1>, kUnknowns> m{};
    for (const Sample& s : samples) {
        const double w = 1.0 / (s.ms * s.ms);
        for (int i = 0; i < kUnknowns; ++i) {
            for (int j = 0; j < kUnknowns; ++j) m[i][j] += w * s.x[i] * s.x[j];
            m[i][kUnknowns] += w * s.x[i] * s.ms;
        }
    }
    for (int i = 0; i < kUnknowns; ++i)
        if (!(free & (1u << i))) { // the equation x_i = 0
            m[i].fill(0.0);
            m[i][i] = 1.0;
            for (int k = 0; k < kUnknowns; ++k)
                if (k != i) m[k][i] = 0.0;
        }
    Vector scale{};
    for (int j = 0; j < kUnknowns; ++j) {
        for (int i = 0; i < kUnknowns; ++i) scale[j] = std::max(scale[j], std::abs(m[i][j]));
        if (scale[j] == 0.0) return std::nullopt;
        for (int i = 0; i < kUnknowns; ++i) m[i][j] /= scale[j];
    }
    for (int c = 0; c < kUnknowns; ++c) {
        int pivot = c;
        for (int r = c + 1; r < kUnknowns; ++r)
            if (std::abs(m[r][c]) > std::abs(m[pivot][c])) pivot = r;
        if (std::abs(m[pivot][c]) < 1e-12) return std::nullopt;
        std::swap(m[c], m[pivot]);
        for (int r = 0; r < kUnknowns; ++r)
            if (r != c) {
                const double f = m[r][c] / m[c][c];
                for (int j = c; j <= kUnknowns; ++j) m[r][j] -= f * m[c][j];
            }
    }
    Vector x{};
    for (int i = 0; i < kUnknowns; ++i) x[i] = m[i][kUnknowns] / m[i][i] / scale[i];
    return x;
}

double predicted(const Sample& s, const Vector& c) {
    double sum = 0.0;
    for (int i = 0; i < kUnknowns; ++i) sum += c[i] * s.x[i];
    return sum;
}

FitQuality quality(const std::vector<Sample>& samples, const Vector& c, ShadingMode mode) {
    std::vector<double> relative;
    for (const Sample& s : samples)
        if (s.mode == mode) relative.push_back(std::abs(predicted(s, c) - s.ms) / s.ms);
    std::sort(relative.begin(), relative.end());
    FitQuality q;
    q.cells = relative.size();
    const std::size_t n = relative.size();
    q.medianRelativeError = n % 2 ? relative[n / 2] : 0.5 * (relative[n / 2 - 1] + relative[n / 2]);
    q.largestRelativeError = relative.back();
    return q;
}

} // namespace

CostModelFit fitCostModel(const BenchResults& results, render::BackendKind backend) {
    std::vector<Sample> samples;
    std::array<std::size_t, 3> perMode{};
    std::size_t firstShard = 0;
    for (const BenchRow& row : results.rows) {
        const BenchCell& c = row.cell;
        if (c.backend != backend || c.precision != Precision::Highp || c.interpolation != Interpolation::Perspective ||
            c.lights != 1 || c.isAuto() || !(row.timing.medianMs > 0.0) || !std::isfinite(row.timing.medianMs))
            continue;
        // One machine's frames: a fit across shards would mix machines.
        if (!samples.empty() && row.shard != firstShard)
            throw Error("fitting the cost on {}: the cells were measured in more than one shard (shards {} and {}); fit "
                        "one machine's run",
                        render::toString(backend), firstShard + 1, row.shard + 1);
        firstShard = row.shard;
        Sample s{{}, row.timing.medianMs, c.mode};
        s.x[0] = 1.0;
        s.x[1 + 2 * modeIndex(c.mode)] = static_cast<double>(row.triangles);
        s.x[2 + 2 * modeIndex(c.mode)] = static_cast<double>(row.coveredPixels);
        samples.push_back(s);
        ++perMode[modeIndex(c.mode)];
    }
    for (ShadingMode mode : kAllShadingModes)
        if (perMode[modeIndex(mode)] < 3)
            throw Error("fitting the cost of {} on {}: {} one-light highp perspective cells, at least 3 needed",
                        toString(mode), render::toString(backend), perMode[modeIndex(mode)]);
    // The best fit with every coefficient >= 0: of the subsets of free unknowns, the one with the
    // least residual whose solution has no negative coefficient.
    Vector best{};
    double bestResidual = std::numeric_limits<double>::infinity();
    for (unsigned free = 1; free < (1u << kUnknowns); ++free) {
        const auto c = solve(samples, free);
        if (!c || std::any_of(c->begin(), c->end(), [](double v) { return v < 0.0; })) continue;
        double residual = 0.0;
        for (const Sample& s : samples) {
            const double r = (predicted(s, *c) - s.ms) / s.ms;
            residual += r * r;
        }
        if (residual < bestResidual) {
            bestResidual = residual;
            best = *c;
        }
    }
    if (!std::isfinite(bestResidual))
        throw Error("fitting the cost model of {}: no fit with non-negative coefficients", render::toString(backend));
    CostModelFit fit;
    fit.model.frameMs = best[0];
    fit.model.flat = {best[1], best[2]};
    fit.model.gouraud = {best[3], best[4]};
    fit.model.phong = {best[5], best[6]};
    fit.flat = quality(samples, best, ShadingMode::Flat);
    fit.gouraud = quality(samples, best, ShadingMode::Gouraud);
    fit.phong = quality(samples, best, ShadingMode::Phong);
    return fit;
}

} // namespace shadelab::bench
