// The bench's error measures (app/bench/accuracy.h) and its quantiles, on images whose answer
// is known by hand.
#include <cmath>

#include <gtest/gtest.h>

#include "bench/accuracy.h"
#include "bench/bench_run.h"
#include "core/error.h"

namespace shadelab::bench {
namespace {

constexpr Rgba8 kBackground{26, 26, 26, 0};

// An exact result of w x h pixels: the left `covered` columns fully covered in `color`, the
// rest background; specular weighting `specular` on the covered part.
exact::ExactResult exactImage(int w, int h, int covered, Rgba8 color, float specular = 0.0f) {
    exact::ExactResult result;
    result.color = Image(w, h, kBackground);
    result.coverage.assign(static_cast<std::size_t>(w * h), 0.0f);
    result.specular.assign(static_cast<std::size_t>(w * h), 0.0f);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < covered; ++x) {
            result.color.set(x, y, color);
            result.coverage[static_cast<std::size_t>(y * w + x)] = 1.0f;
            result.specular[static_cast<std::size_t>(y * w + x)] = specular;
        }
    return result;
}

TEST(BenchAccuracy, IdenticalImagesHaveNoError) {
    const exact::ExactResult exact = exactImage(10, 10, 5, {200, 100, 50, 255});
    const Accuracy a = measureAccuracy(exact.color, exact);
    EXPECT_EQ(a.footprintPixels, 50u);
    EXPECT_EQ(a.rmse, 0.0);
    EXPECT_EQ(a.maxError, 0.0);
    EXPECT_EQ(a.p99Error, 0.0);
    EXPECT_EQ(a.silhouetteMismatchPixels, 0u);
}

TEST(BenchAccuracy, RmseMaxAndPercentileByHand) {
    const exact::ExactResult exact = exactImage(10, 10, 10, {100, 100, 100, 255}, 0.5f);
    Image image = exact.color;
    // One pixel off by 30 in red only: squares 900 over 100 pixels x 3 channels.
    image.set(3, 4, {130, 100, 100, 255});
    const Accuracy a = measureAccuracy(image, exact);
    EXPECT_EQ(a.footprintPixels, 100u);
    EXPECT_NEAR(a.rmse, std::sqrt(900.0 / 300.0), 1e-12);
    EXPECT_EQ(a.maxError, 30.0);
    EXPECT_EQ(a.p99Error, 0.0); // 99 of 100 pixels are exact
    EXPECT_EQ(a.highlightPixels, 100u);
    EXPECT_NEAR(a.highlightRmse, a.rmse, 1e-12);
    EXPECT_NEAR(a.interiorRmse, a.rmse, 1e-12);
    EXPECT_EQ(a.interiorMaxError, 30.0);
    // Two pixels off: the 99th percentile now reaches the error.
    image.set(5, 5, {100, 110, 100, 255});
    EXPECT_EQ(measureAccuracy(image, exact).p99Error, 10.0);
}

TEST(BenchAccuracy, SilhouetteMismatchCountsCoverageDisagreements) {
    const exact::ExactResult exact = exactImage(8, 4, 4, {200, 200, 200, 255});
    Image image = exact.color;
    // The render draws one column too many, and misses one covered pixel.
    for (int y = 0; y < 4; ++y)
        image.set(4, y, {200, 200, 200, 255});
    image.set(0, 0, kBackground);
    const Accuracy a = measureAccuracy(image, exact);
    EXPECT_EQ(a.footprintPixels, 20u); // 16 covered exactly + 4 drawn only by the render
    EXPECT_EQ(a.silhouetteMismatchPixels, 5u);
    EXPECT_NEAR(a.silhouetteMismatchPercent(), 25.0, 1e-12);
    EXPECT_EQ(a.highlightPixels, 0u); // no specular in this exact image
}

TEST(BenchAccuracy, SizeMismatchIsAnError) {
    const exact::ExactResult exact = exactImage(8, 4, 4, {200, 200, 200, 255});
    EXPECT_THROW(measureAccuracy(Image(4, 4), exact), Error);
}

TEST(BenchQuantile, InterpolatesBetweenSortedValues) {
    EXPECT_EQ(quantile({}, 0.5), 0.0);
    EXPECT_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
    EXPECT_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.5), 2.5);
    EXPECT_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 0.0), 1.0);
    EXPECT_EQ(quantile({4.0, 1.0, 3.0, 2.0}, 1.0), 4.0);
    EXPECT_NEAR(quantile({0.0, 10.0}, 0.25), 2.5, 1e-12);
}

} // namespace
} // namespace shadelab::bench
