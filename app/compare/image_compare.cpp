#include "compare/image_compare.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/image_library.h"

namespace shadelab {
namespace {

std::string number(double value) {
    if (std::isinf(value)) return "inf";
    return fmt::format("{:.4g}", value);
}

} // namespace

int channelDifference(Rgba8 a, Rgba8 b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

const char* toString(CompareVerdict verdict) {
    switch (verdict) {
    case CompareVerdict::Pass:
        return "PASS";
    case CompareVerdict::Warn:
        return "WARNING";
    case CompareVerdict::Fail:
        return "FAILURE";
    }
    return "?";
}

double CompareResult::failingPercent() const {
    return pixelCount()
               ? 100.0 * static_cast<double>(failingPixels) / static_cast<double>(pixelCount())
               : 0.0;
}

CompareResult compareImages(const Image& a, const Image& b, const CompareThresholds& t,
                            std::optional<Rgba8> background) {
    if (a.width() != b.width() || a.height() != b.height())
        throw Error("images differ in size: {}x{} and {}x{}", a.width(), a.height(), b.width(),
                    b.height());
    CompareResult result;
    result.width = a.width();
    result.height = a.height();
    ImageDifference failing;
    std::string error;
    if (!imageLibrary().compare(a.data(), b.data(), a.width(), a.height(),
                                static_cast<float>(t.fail), static_cast<float>(t.warn), failing,
                                error))
        throw Error("comparing images: {}", error);
    result.maxError = failing.maxError * 255.0;
    result.maxX = failing.maxX;
    result.maxY = failing.maxY;
    result.meanError = failing.meanError * 255.0;
    result.rmse = failing.rmsError * 255.0;
    result.psnr = failing.rmsError > 0.0 ? failing.psnr : kInfinity;
    result.failingPixels = failing.failing;
    result.warningPixels = failing.warning;

    if (background) {
        std::size_t onlyA = 0, onlyB = 0;
        for (int y = 0; y < a.height(); ++y)
            for (int x = 0; x < a.width(); ++x) {
                const bool inA = a.at(x, y) != *background, inB = b.at(x, y) != *background;
                onlyA += inA && !inB;
                onlyB += inB && !inA;
            }
        result.coveredOnlyInA = onlyA;
        result.coveredOnlyInB = onlyB;
    }

    // idiff's verdict.
    const double pixels = static_cast<double>(result.pixelCount());
    const double maxFraction = failing.maxError;
    if (static_cast<double>(result.failingPixels) > pixels * t.failPercent / 100.0 ||
        maxFraction > t.hardFail)
        result.verdict = CompareVerdict::Fail;
    else if (static_cast<double>(result.warningPixels) > pixels * t.warnPercent / 100.0 ||
             maxFraction > t.hardWarn)
        result.verdict = CompareVerdict::Warn;
    return result;
}

std::string CompareResult::summary() const {
    std::string out;
    out += fmt::format("pixels: {} ({}x{})\n", pixelCount(), width, height);
    out += fmt::format("max error: {} / 255 at ({}, {})\n", number(maxError), maxX, maxY);
    out += fmt::format("mean error: {} / 255\n", number(meanError));
    out += fmt::format("RMSE: {} / 255, PSNR: {} dB\n", number(rmse), number(psnr));
    out += fmt::format("over the fail threshold: {} pixels ({}%), over the warn threshold: {}\n",
                       failingPixels, number(failingPercent()), warningPixels);
    if (coveredOnlyInA)
        out += fmt::format("coverage: {} pixels drawn only in the first, {} only in the second\n",
                           *coveredOnlyInA, *coveredOnlyInB);
    out += fmt::format("result: {}\n", toString(verdict));
    return out;
}

std::string CompareResult::json() const {
    const auto jsonNumber = [](double v) {
        return std::isfinite(v) ? fmt::format("{}", v) : "null";
    };
    std::string coverage = "null";
    if (coveredOnlyInA)
        coverage = fmt::format("{{\"only_first\": {}, \"only_second\": {}}}", *coveredOnlyInA,
                               *coveredOnlyInB);
    return fmt::format(
        "{{\"width\": {}, \"height\": {}, \"max_error\": {}, \"max_x\": {}, \"max_y\": {}, "
        "\"mean_error\": {}, \"rmse\": {}, \"psnr\": {}, \"failing_pixels\": {}, "
        "\"failing_percent\": {}, \"warning_pixels\": {}, \"coverage\": {}, \"result\": \"{}\"}}\n",
        width, height, jsonNumber(maxError), maxX, maxY, jsonNumber(meanError), jsonNumber(rmse),
        jsonNumber(psnr), failingPixels, jsonNumber(failingPercent()), warningPixels, coverage,
        toString(verdict));
}

Image differenceHeatmap(const Image& a, const Image& b, std::optional<Rgba8> background) {
    if (a.width() != b.width() || a.height() != b.height())
        throw Error("images differ in size: {}x{} and {}x{}", a.width(), a.height(), b.width(),
                    b.height());
    Image out(a.width(), a.height());
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const Rgba8 pa = a.at(x, y), pb = b.at(x, y);
            const int d = channelDifference(pa, pb);
            if (background && ((pa == *background) != (pb == *background))) {
                out.set(x, y, kHeatmapCoverageColor);
            } else if (d == 0) {
                const auto grey =
                    static_cast<std::uint8_t>((pa.r * 54 + pa.g * 183 + pa.b * 19) / 256 / 3);
                out.set(x, y, {grey, grey, grey, 255});
            } else {
                for (const HeatmapBand& band : kHeatmapBands)
                    if (d <= band.to) {
                        out.set(x, y, band.color);
                        break;
                    }
            }
        }
    return out;
}

double parseThreshold(const std::string& option, const std::string& text) {
    const auto slash = text.find('/');
    const auto parse = [&](std::string_view s) {
        double value = 0.0;
        auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        if (ec != std::errc() || end != s.data() + s.size() || !std::isfinite(value) || value < 0.0)
            throw Error("{} '{}': expected a non-negative number such as 0.004 or 1/255", option,
                        text);
        return value;
    };
    if (slash == std::string::npos) return parse(text);
    const double denominator = parse(std::string_view(text).substr(slash + 1));
    if (denominator == 0.0) throw Error("{} '{}': division by zero", option, text);
    return parse(std::string_view(text).substr(0, slash)) / denominator;
}

} // namespace shadelab
