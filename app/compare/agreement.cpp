#include "compare/agreement.h"

#include <algorithm>
#include <cstdlib>

#include <fmt/format.h>

#include "core/error.h"

namespace shadelab {
namespace {

int difference(Rgba8 a, Rgba8 b) {
    return std::max(
        {std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b), std::abs(a.a - b.a)});
}

} // namespace

double Agreement::withinOnePercent() const {
    if (pixels == 0) return 100.0;
    const std::size_t outside = offByTwoOrThree + offByMore + coverageMismatch;
    return 100.0 * static_cast<double>(pixels - outside) / static_cast<double>(pixels);
}

std::string Agreement::summary() const {
    return fmt::format("{} pixels, {} covered: exact {}, off by 1: {}, by 2-3: {}, by more: {} "
                       "({} away from edges), max {} ({} away from edges); coverage mismatches "
                       "{} ({} away from edges); within 1/255: {:.4f}%",
                       pixels, covered, exact, offByOne, offByTwoOrThree, offByMore,
                       offByMoreAwayFromEdges, maxDifference, maxDifferenceAwayFromEdges,
                       coverageMismatch, coverageMismatchAwayFromEdges, withinOnePercent());
}

Agreement measureAgreement(const Image& gpu, const Image& reference) {
    if (gpu.width() != reference.width() || gpu.height() != reference.height())
        throw Error("images differ in size: {}x{} and {}x{}", gpu.width(), gpu.height(),
                    reference.width(), reference.height());
    const int w = reference.width(), h = reference.height();
    const auto covered = [](const Image& image, int x, int y) { return image.at(x, y).a != 0; };
    const auto atEdge = [&](int x, int y) {
        const bool here = covered(reference, x, y);
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                if (covered(reference, nx, ny) != here) return true;
                if (here && difference(reference.at(nx, ny), reference.at(x, y)) > 3) return true;
            }
        return false;
    };
    const auto likeANeighbour = [&](int x, int y) {
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                const int nx = x + dx, ny = y + dy;
                if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                if (covered(reference, nx, ny) &&
                    difference(gpu.at(x, y), reference.at(nx, ny)) <= 1)
                    return true;
            }
        return false;
    };
    Agreement a;
    a.pixels = static_cast<std::size_t>(w) * h;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const bool inGpu = covered(gpu, x, y), inReference = covered(reference, x, y);
            a.covered += inReference;
            if (inGpu != inReference) {
                ++a.coverageMismatch;
                if (!atEdge(x, y)) ++a.coverageMismatchAwayFromEdges;
                continue;
            }
            if (!inGpu) continue;
            const int d = difference(gpu.at(x, y), reference.at(x, y));
            a.maxDifference = std::max(a.maxDifference, d);
            if (d == 0)
                ++a.exact;
            else if (d == 1)
                ++a.offByOne;
            else if (d <= 3)
                ++a.offByTwoOrThree;
            else
                ++a.offByMore;
            const bool neighbourLike = d > 1 && likeANeighbour(x, y);
            a.likeANeighbour += neighbourLike;
            if (d > 1 && !atEdge(x, y)) {
                a.maxDifferenceAwayFromEdges = std::max(a.maxDifferenceAwayFromEdges, d);
                if (!neighbourLike)
                    a.maxDifferenceAwayFromEdgesUnlikeNeighbours =
                        std::max(a.maxDifferenceAwayFromEdgesUnlikeNeighbours, d);
                if (d > 3) ++a.offByMoreAwayFromEdges;
            } else if (d <= 1) {
                a.maxDifferenceAwayFromEdges = std::max(a.maxDifferenceAwayFromEdges, d);
                a.maxDifferenceAwayFromEdgesUnlikeNeighbours =
                    std::max(a.maxDifferenceAwayFromEdgesUnlikeNeighbours, d);
            }
        }
    return a;
}

std::string checkAgreement(const Agreement& a, const AgreementTolerance& t) {
    std::string problems;
    const auto add = [&](const std::string& problem) {
        problems += (problems.empty() ? "" : "; ") + problem;
    };
    if (a.withinOnePercent() < t.minWithinOnePercent)
        add(fmt::format("only {:.4f}% of pixels within 1/255 (at least {}% required)",
                        a.withinOnePercent(), t.minWithinOnePercent));
    const int awayFromEdges = t.neighbourLikeAtEdges ? a.maxDifferenceAwayFromEdgesUnlikeNeighbours
                                                     : a.maxDifferenceAwayFromEdges;
    if (awayFromEdges > t.maxDifferenceAwayFromEdges)
        add(fmt::format("{}/255 away from an edge (at most {} allowed)", awayFromEdges,
                        t.maxDifferenceAwayFromEdges));
    const double mismatchPercent =
        a.pixels ? 100.0 * static_cast<double>(a.coverageMismatch) / static_cast<double>(a.pixels)
                 : 0.0;
    if (mismatchPercent > t.maxCoverageMismatchPercent)
        add(fmt::format("coverage differs on {} pixels ({:.4f}%, at most {}% allowed)",
                        a.coverageMismatch, mismatchPercent, t.maxCoverageMismatchPercent));
    if (a.coverageMismatchAwayFromEdges > t.maxCoverageMismatchAwayFromEdges)
        add(fmt::format("coverage differs on {} pixels away from any edge",
                        a.coverageMismatchAwayFromEdges));
    return problems;
}

} // namespace shadelab
