#pragma once
// How far one rendered image is from the exact one (app/exact/), in the terms the bench
// reports: errors in 8-bit steps over the object's footprint, in the highlight, and at the
// silhouette.
#include <cstddef>

#include "core/image.h"
#include "exact/exact_renderer.h"

namespace shadelab::bench {

struct Accuracy {
    // Over the footprint: pixels that the exact image covers at all, or the image draws
    // (alpha > 0). Per pixel the error is the largest RGB channel difference.
    std::size_t footprintPixels = 0;
    double rmse = 0.0;     // root mean square over the footprint's RGB channels
    double maxError = 0.0; // the largest channel difference anywhere
    double p99Error = 0.0; // 99th percentile of the per-pixel error over the footprint
    // Where the exact image's specular weighting is at least kHighlightThreshold.
    std::size_t highlightPixels = 0;
    double highlightRmse = 0.0;
    // Pixels the exact image covers fully and the image draws: shading error without edges.
    double interiorRmse = 0.0;
    double interiorMaxError = 0.0;
    // Silhouette: drawn in the image (alpha > 0) but under half covered in the exact image, or
    // the other way round.
    std::size_t silhouetteMismatchPixels = 0;
    double silhouetteMismatchPercent() const;
};

inline constexpr float kHighlightThreshold = 0.1f;

// Throws Error when the sizes differ. `image` must have been cleared to alpha 0.
Accuracy measureAccuracy(const Image& image, const exact::ExactResult& exact);

} // namespace shadelab::bench
