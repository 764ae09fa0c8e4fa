#include "bench/accuracy.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace shadelab::bench {

double Accuracy::silhouetteMismatchPercent() const {
    return footprintPixels == 0 ? 0.0
                                : 100.0 * static_cast<double>(silhouetteMismatchPixels) /
                                      static_cast<double>(footprintPixels);
}

Accuracy measureAccuracy(const Image& image, const exact::ExactResult& exact) {
    const Image& truth = exact.color;
    if (image.width() != truth.width() || image.height() != truth.height())
        throw Error("measuring accuracy: the image is {}x{}, the exact image {}x{}", image.width(),
                    image.height(), truth.width(), truth.height());
    Accuracy accuracy;
    std::array<std::size_t, 256> histogram{}; // per-pixel error, 0..255 steps
    double squares = 0.0, highlightSquares = 0.0, interiorSquares = 0.0;
    std::size_t interiorPixels = 0;
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x) {
            const std::size_t index =
                static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) +
                static_cast<std::size_t>(x);
            const float coverage = exact.coverage[index];
            const Rgba8 a = image.at(x, y), b = truth.at(x, y);
            const bool drawn = a.a > 0;
            if (!drawn && coverage <= 0.0f) continue;
            ++accuracy.footprintPixels;
            const std::array<int, 3> difference{std::abs(a.r - b.r), std::abs(a.g - b.g),
                                                std::abs(a.b - b.b)};
            double pixelSquares = 0.0;
            int pixelError = 0;
            for (int d : difference) {
                pixelSquares += static_cast<double>(d * d);
                pixelError = std::max(pixelError, d);
            }
            squares += pixelSquares;
            ++histogram[static_cast<std::size_t>(pixelError)];
            if (drawn != (coverage >= 0.5f)) ++accuracy.silhouetteMismatchPixels;
            if (exact.specular[index] >= kHighlightThreshold) {
                ++accuracy.highlightPixels;
                highlightSquares += pixelSquares;
            }
            if (drawn && coverage >= 1.0f) {
                ++interiorPixels;
                interiorSquares += pixelSquares;
                accuracy.interiorMaxError =
                    std::max(accuracy.interiorMaxError, static_cast<double>(pixelError));
            }
        }
    const auto rms = [](double sum, std::size_t pixels) {
        return pixels == 0 ? 0.0 : std::sqrt(sum / (3.0 * static_cast<double>(pixels)));
    };
    accuracy.rmse = rms(squares, accuracy.footprintPixels);
    accuracy.highlightRmse = rms(highlightSquares, accuracy.highlightPixels);
    accuracy.interiorRmse = rms(interiorSquares, interiorPixels);
    // The 99th percentile: the smallest error that at least 99% of the footprint stays within.
    std::size_t seen = 0;
    bool percentileFound = false;
    const double wanted = 0.99 * static_cast<double>(accuracy.footprintPixels);
    for (std::size_t error = 0; error < histogram.size(); ++error) {
        seen += histogram[error];
        if (!percentileFound && static_cast<double>(seen) >= wanted) {
            accuracy.p99Error = static_cast<double>(error);
            percentileFound = true;
        }
        if (histogram[error] > 0) accuracy.maxError = static_cast<double>(error);
    }
    return accuracy;
}

} // namespace shadelab::bench
