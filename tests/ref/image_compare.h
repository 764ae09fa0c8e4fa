#pragma once
// A small image comparison for the reference tests: per pixel the largest channel difference,
// how many pixels differ by one unorm step or by more, and coverage mismatches (one image shows
// the background there, the other does not). The tests clear to alpha 0, which no opaque
// surface writes, so coverage is told by alpha and never by a colour that equals the
// background's. "Away from an edge": the pixel and its 8 neighbours are covered in both
// images and the expected image has no step of more than 3 between them (silhouettes and
// the colour steps between flat-shaded triangles are edges).
#include <algorithm>
#include <array>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

#include "core/image.h"

namespace shadelab::test {

struct ImageDiff {
    int pixels = 0;
    int maxDiff = 0;         // over all pixels that both images cover
    int maxDiffInterior = 0; // over covered pixels away from the silhouette (3x3 all covered)
    int offByOne = 0;
    int offByMore = 0; // > 1, coverage mismatches excluded
    int coverageMismatch = 0;
    std::array<int, 256> histogram{}; // of the largest channel difference, covered pixels
    std::string examples;             // the first few differing pixels, expected vs actual

    double withinOneFraction() const {
        return 1.0 - static_cast<double>(offByMore + coverageMismatch) / pixels;
    }
    std::string summary() const {
        std::string text = fmt::format(
            "{} pixels: max diff {} ({} away from the silhouette), off by 1: {}, off by more: "
            "{}, coverage mismatches: {}; diff histogram:",
            pixels, maxDiff, maxDiffInterior, offByOne, offByMore, coverageMismatch);
        for (int d = 0; d < 256; ++d)
            if (histogram[d]) text += fmt::format(" {}:{}", d, histogram[d]);
        if (!examples.empty()) text += "; e.g." + examples;
        return text;
    }
};

inline int channelDiff(Rgba8 a, Rgba8 b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

inline ImageDiff compareImages(const Image& expected, const Image& actual, Rgba8 background) {
    ImageDiff diff;
    const int w = expected.width(), h = expected.height();
    diff.pixels = w * h;
    const auto covered = [&](const Image& image, int x, int y) {
        return background.a == 0 ? image.at(x, y).a != 0 : !(image.at(x, y) == background);
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool a = covered(expected, x, y), b = covered(actual, x, y);
            if (a != b) {
                ++diff.coverageMismatch;
                continue;
            }
            const int d = channelDiff(expected.at(x, y), actual.at(x, y));
            ++diff.histogram[static_cast<std::size_t>(d)];
            if (d > 0 && diff.offByOne + diff.offByMore < 4) {
                const Rgba8 e = expected.at(x, y), g = actual.at(x, y);
                diff.examples += fmt::format(" ({},{}): {},{},{} vs {},{},{}", x, y, e.r, e.g, e.b,
                                             g.r, g.g, g.b);
            }
            if (d == 1) ++diff.offByOne;
            if (d > 1) ++diff.offByMore;
            diff.maxDiff = std::max(diff.maxDiff, d);
            bool interior = true;
            for (int dy = -1; dy <= 1 && interior; ++dy)
                for (int dx = -1; dx <= 1 && interior; ++dx) {
                    const int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
                    interior = a && covered(expected, nx, ny) && covered(actual, nx, ny) &&
                               channelDiff(expected.at(nx, ny), expected.at(x, y)) <= 3;
                }
            if (interior) diff.maxDiffInterior = std::max(diff.maxDiffInterior, d);
        }
    return diff;
}

} // namespace shadelab::test
