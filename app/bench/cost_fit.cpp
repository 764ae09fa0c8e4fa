#include "bench/cost_fit.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "core/error.h"
#include "core/statistics.h"

namespace shadelab::bench {

FitQuality fitQuality(const std::vector<double>& predictedMs,
                      const std::vector<double>& measuredMs) {
    std::vector<double> relative;
    for (std::size_t i = 0; i < std::min(predictedMs.size(), measuredMs.size()); ++i)
        if (measuredMs[i] > 0.0)
            relative.push_back(std::abs(predictedMs[i] - measuredMs[i]) / measuredMs[i]);
    FitQuality q;
    q.cells = relative.size();
    if (relative.empty()) return q;
    q.largestRelativeError = *std::max_element(relative.begin(), relative.end());
    q.medianRelativeError = median(std::move(relative));
    return q;
}

namespace {

constexpr double kTolerance = 1e-10;

// The samples as A c = 1, "every prediction equals its measurement": rows scaled by 1 / ms, so
// the residual is the relative error; columns scaled to their largest value, for conditioning
// (`scale`, 0 for a term no sample counts).
struct ScaledSystem {
    Eigen::MatrixXd a;
    Eigen::VectorXd scale;
};

ScaledSystem relativeSystem(const std::vector<FitSample>& samples) {
    constexpr int k = static_cast<int>(choice::kCostTerms);
    const int n = static_cast<int>(samples.size());
    ScaledSystem system{Eigen::MatrixXd(n, k), Eigen::VectorXd(k)};
    Eigen::MatrixXd& a = system.a;
    for (int i = 0; i < n; ++i) {
        if (!(samples[i].ms > 0.0) || !std::isfinite(samples[i].ms))
            throw Error("fitting the cost model: a frame of {} ms", samples[i].ms);
        for (int j = 0; j < k; ++j)
            a(i, j) = samples[i].counts[j] / samples[i].ms;
    }
    for (int j = 0; j < k; ++j) {
        system.scale(j) = a.col(j).cwiseAbs().maxCoeff();
        if (system.scale(j) > 0.0) a.col(j) /= system.scale(j);
    }
    return system;
}

// Least squares on the free columns of `a`, the others 0.
Eigen::VectorXd solveOnFree(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                            const std::vector<char>& free) {
    const int k = static_cast<int>(a.cols());
    std::vector<int> columns;
    for (int j = 0; j < k; ++j)
        if (free[j]) columns.push_back(j);
    Eigen::MatrixXd sub(a.rows(), static_cast<int>(columns.size()));
    for (std::size_t c = 0; c < columns.size(); ++c)
        sub.col(static_cast<int>(c)) = a.col(columns[c]);
    const Eigen::VectorXd s = sub.colPivHouseholderQr().solve(b);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(k);
    for (std::size_t c = 0; c < columns.size(); ++c)
        z(columns[c]) = s(static_cast<int>(c));
    return z;
}

// The inner loop: solves on the free set; where a free coefficient would turn negative, steps
// from `x` towards the solution only until the first reaches 0, and takes those at 0 out of the
// free set. `x` stays non-negative.
void solveKeepingPositive(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                          std::vector<char>& free, Eigen::VectorXd& x) {
    const int k = static_cast<int>(a.cols());
    for (int inner = 0; inner < 3 * k; ++inner) {
        const Eigen::VectorXd z = solveOnFree(a, b, free);
        bool positive = true;
        for (int j = 0; j < k; ++j)
            if (free[j] && z(j) <= kTolerance) positive = false;
        if (positive) {
            x = z;
            return;
        }
        double alpha = 1.0;
        for (int j = 0; j < k; ++j)
            if (free[j] && z(j) <= kTolerance) alpha = std::min(alpha, x(j) / (x(j) - z(j)));
        x += alpha * (z - x);
        for (int j = 0; j < k; ++j)
            if (free[j] && x(j) <= kTolerance) {
                free[j] = 0;
                x(j) = 0.0;
            }
    }
}

// Lawson and Hanson: grow the set of free (positive) coefficients one at a time by the
// steepest descent, solving least squares on it and stepping back where one would turn
// negative. A column whose scale is 0 is never freed.
Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b,
                                        const Eigen::VectorXd& scale) {
    const int k = static_cast<int>(a.cols());
    std::vector<char> free(k, 0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
    for (int iteration = 0; iteration < 3 * k; ++iteration) {
        const Eigen::VectorXd w = a.transpose() * (b - a * x);
        int best = -1;
        for (int j = 0; j < k; ++j)
            if (!free[j] && scale(j) > 0.0 && w(j) > kTolerance && (best < 0 || w(j) > w(best)))
                best = j;
        if (best < 0) break;
        free[best] = 1;
        solveKeepingPositive(a, b, free, x);
    }
    return x;
}

} // namespace

choice::CostModel fitCostTerms(const std::vector<FitSample>& samples) {
    if (samples.empty()) throw Error("fitting the cost model: no measured frames");
    constexpr int k = static_cast<int>(choice::kCostTerms);
    const ScaledSystem system = relativeSystem(samples);
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(static_cast<int>(samples.size()));
    const Eigen::VectorXd x = nonNegativeLeastSquares(system.a, b, system.scale);
    choice::CostModel model;
    for (int j = 0; j < k; ++j)
        model.ms[j] = system.scale(j) > 0.0 ? std::max(0.0, x(j) / system.scale(j)) : 0.0;
    return model;
}

} // namespace shadelab::bench
