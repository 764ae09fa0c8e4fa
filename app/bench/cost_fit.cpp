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

choice::CostModel fitCostTerms(const std::vector<FitSample>& samples) {
    if (samples.empty()) throw Error("fitting the cost model: no measured frames");
    constexpr int k = static_cast<int>(choice::kCostTerms);
    const int n = static_cast<int>(samples.size());
    // Rows scaled by 1 / ms: A c = 1 is "every prediction equals its measurement", and the
    // residual is the relative error. Columns scaled to their largest value, for conditioning.
    Eigen::MatrixXd a(n, k);
    for (int i = 0; i < n; ++i) {
        if (!(samples[i].ms > 0.0) || !std::isfinite(samples[i].ms))
            throw Error("fitting the cost model: a frame of {} ms", samples[i].ms);
        for (int j = 0; j < k; ++j)
            a(i, j) = samples[i].counts[j] / samples[i].ms;
    }
    Eigen::VectorXd scale(k);
    for (int j = 0; j < k; ++j) {
        scale(j) = a.col(j).cwiseAbs().maxCoeff();
        if (scale(j) > 0.0) a.col(j) /= scale(j);
    }
    const Eigen::VectorXd b = Eigen::VectorXd::Ones(n);

    // Lawson and Hanson: grow the set of free (positive) coefficients one at a time by the
    // steepest descent, solving least squares on it and stepping back where one would turn
    // negative.
    std::vector<char> free(k, 0);
    Eigen::VectorXd x = Eigen::VectorXd::Zero(k);
    const auto solveFree = [&] {
        std::vector<int> columns;
        for (int j = 0; j < k; ++j)
            if (free[j]) columns.push_back(j);
        Eigen::MatrixXd sub(n, static_cast<int>(columns.size()));
        for (std::size_t c = 0; c < columns.size(); ++c)
            sub.col(static_cast<int>(c)) = a.col(columns[c]);
        const Eigen::VectorXd s = sub.colPivHouseholderQr().solve(b);
        Eigen::VectorXd z = Eigen::VectorXd::Zero(k);
        for (std::size_t c = 0; c < columns.size(); ++c)
            z(columns[c]) = s(static_cast<int>(c));
        return z;
    };
    constexpr double tolerance = 1e-10;
    for (int iteration = 0; iteration < 3 * k; ++iteration) {
        const Eigen::VectorXd w = a.transpose() * (b - a * x);
        int best = -1;
        for (int j = 0; j < k; ++j)
            if (!free[j] && scale(j) > 0.0 && w(j) > tolerance && (best < 0 || w(j) > w(best)))
                best = j;
        if (best < 0) break;
        free[best] = 1;
        for (int inner = 0; inner < 3 * k; ++inner) {
            const Eigen::VectorXd z = solveFree();
            bool positive = true;
            for (int j = 0; j < k; ++j)
                if (free[j] && z(j) <= tolerance) positive = false;
            if (positive) {
                x = z;
                break;
            }
            double alpha = 1.0;
            for (int j = 0; j < k; ++j)
                if (free[j] && z(j) <= tolerance) alpha = std::min(alpha, x(j) / (x(j) - z(j)));
            x += alpha * (z - x);
            for (int j = 0; j < k; ++j)
                if (free[j] && x(j) <= tolerance) {
                    free[j] = 0;
                    x(j) = 0.0;
                }
        }
    }
    choice::CostModel model;
    for (int j = 0; j < k; ++j)
        model.ms[j] = scale(j) > 0.0 ? std::max(0.0, x(j) / scale(j)) : 0.0;
    return model;
}

} // namespace shadelab::bench
