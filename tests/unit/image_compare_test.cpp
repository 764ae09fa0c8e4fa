// Image comparison: idiff's thresholds and verdicts, coverage, the heatmap, threshold parsing.
#include <gtest/gtest.h>

#include "compare/image_compare.h"
#include "core/error.h"

namespace shadelab {
namespace {

constexpr Rgba8 kBackground{10, 10, 10, 255};

TEST(ImageCompare, IdenticalImagesPass) {
    const Image a(8, 8, {100, 150, 200, 255});
    const CompareResult r = compareImages(a, a, {});
    EXPECT_EQ(r.verdict, CompareVerdict::Pass);
    EXPECT_EQ(r.maxError, 0.0);
    EXPECT_EQ(r.failingPixels, 0u);
    EXPECT_TRUE(std::isinf(r.psnr));
}

TEST(ImageCompare, CountsFailingPixelsAgainstThePercentage) {
    Image a(10, 10, {100, 100, 100, 255});
    Image b = a;
    b.set(3, 4, {103, 100, 100, 255}); // 3 steps off in one channel
    b.set(5, 5, {101, 100, 100, 255}); // 1 step off
    CompareThresholds t;
    t.fail = 1.5 / 255.0; // more than one step fails
    CompareResult r = compareImages(a, b, t);
    EXPECT_EQ(r.failingPixels, 1u);
    EXPECT_NEAR(r.maxError, 3.0, 1e-4);
    EXPECT_EQ(r.maxX, 3);
    EXPECT_EQ(r.maxY, 4);
    EXPECT_EQ(r.verdict, CompareVerdict::Fail); // 1% of pixels fail, 0% allowed
    t.failPercent = 1.0;
    t.warn = t.fail;
    t.warnPercent = t.failPercent;
    EXPECT_EQ(compareImages(a, b, t).verdict, CompareVerdict::Pass); // 1% is not more than 1%
    t.hardFail = 2.5 / 255.0;
    EXPECT_EQ(compareImages(a, b, t).verdict, CompareVerdict::Fail); // but 3 steps > hard limit
    t.hardFail = kInfinity;
    t.warn = 0.5 / 255.0;
    t.warnPercent = 1.0;
    EXPECT_EQ(compareImages(a, b, t).verdict, CompareVerdict::Warn); // 2 warning pixels > 1%
}

TEST(ImageCompare, MeanAndRmseAreInEightBitSteps) {
    const Image a(2, 1, {0, 0, 0, 0});
    Image b = a;
    b.set(0, 0, {8, 0, 0, 0}); // one channel of eight is off by 8
    const CompareResult r = compareImages(a, b, {});
    EXPECT_NEAR(r.meanError, 1.0, 1e-4);
    EXPECT_NEAR(r.rmse, std::sqrt(64.0 / 8.0), 1e-4);
}

TEST(ImageCompare, CountsCoverageOnEachSide) {
    Image a(4, 4, kBackground);
    Image b = a;
    a.set(0, 0, {200, 0, 0, 255});
    a.set(1, 0, {200, 0, 0, 255});
    b.set(1, 0, {200, 0, 0, 255});
    b.set(3, 3, {0, 200, 0, 255});
    const CompareResult r = compareImages(a, b, {}, kBackground);
    EXPECT_EQ(r.coveredOnlyInA, 1u);
    EXPECT_EQ(r.coveredOnlyInB, 1u);
    EXPECT_FALSE(compareImages(a, b, {}).coveredOnlyInA.has_value());
}

TEST(ImageCompare, RefusesDifferentSizes) {
    EXPECT_THROW(compareImages(Image(2, 2), Image(2, 3), {}), Error);
}

TEST(ImageCompare, HeatmapColoursTheSizeOfEachDifference) {
    Image a(5, 1, {100, 100, 100, 255});
    Image b = a;
    b.set(1, 0, {101, 100, 100, 255});
    b.set(2, 0, {103, 100, 100, 255});
    b.set(3, 0, {110, 100, 100, 255});
    b.set(4, 0, kBackground);
    const Image heat = differenceHeatmap(a, b, kBackground);
    const Rgba8 same = heat.at(0, 0);
    EXPECT_EQ(same.r, same.g);                           // grey where equal
    EXPECT_EQ(heat.at(1, 0), (Rgba8{40, 90, 255, 255})); // 1 step: blue
    EXPECT_EQ(heat.at(2, 0), (Rgba8{0, 220, 60, 255}));  // 3 steps: green
    EXPECT_EQ(heat.at(3, 0), (Rgba8{255, 230, 0, 255})); // 10 steps: yellow
    EXPECT_EQ(heat.at(4, 0), (Rgba8{255, 0, 255, 255})); // coverage: magenta
}

TEST(ImageCompare, ParsesThresholdsBothWays) {
    EXPECT_DOUBLE_EQ(parseThreshold("--fail", "0.004"), 0.004);
    EXPECT_DOUBLE_EQ(parseThreshold("--fail", "1/255"), 1.0 / 255.0);
    EXPECT_THROW(parseThreshold("--fail", "abc"), Error);
    EXPECT_THROW(parseThreshold("--fail", "-1"), Error);
    EXPECT_THROW(parseThreshold("--fail", "1/0"), Error);
}

} // namespace
} // namespace shadelab
