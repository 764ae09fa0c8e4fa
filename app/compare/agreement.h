#pragma once
// How closely a GPU readback agrees with the CPU reference, in the terms of the pixel tests
// and docs/agreement.md. Both images are rendered with a clear alpha of 0, which no opaque
// surface writes, so coverage is read from alpha. A pixel is "at an edge" when the reference
// has a silhouette (a coverage change) or a colour step of more than 3 between it and one of
// its 8 neighbours: silhouettes, and the steps between flat-shaded triangles.
#include <array>
#include <cstddef>
#include <string>

#include "core/image.h"

namespace shadelab {

struct Agreement {
    std::size_t pixels = 0;
    std::size_t covered = 0; // by the reference
    std::size_t exact = 0;   // among pixels both cover
    std::size_t offByOne = 0;
    std::size_t offByTwoOrThree = 0;
    std::size_t offByMore = 0;
    std::size_t offByMoreAwayFromEdges = 0;
    std::size_t coverageMismatch = 0; // covered in one image only
    std::size_t coverageMismatchAwayFromEdges = 0;
    int maxDifference = 0; // 8-bit steps, largest channel, both covered
    int maxDifferenceAwayFromEdges = 0;

    // Pixels within one step, a coverage mismatch counting as not, in % of all pixels.
    double withinOnePercent() const;
    std::string summary() const;
};

Agreement measureAgreement(const Image& gpu, const Image& reference);

// The rule a case is held to (defaults: the target of issue 3).
struct AgreementTolerance {
    double minWithinOnePercent = 99.95; // colour within 1/255 on at least this share of pixels
    int maxDifferenceAwayFromEdges = 3; // never more than 3/255 away from an edge
    double maxCoverageMismatchPercent = 0.02;         // isolated edge pixels only...
    std::size_t maxCoverageMismatchAwayFromEdges = 0; // ...and none elsewhere
};

// The tolerance the pixel and extremes suites hold llvmpipe (highp) against the reference
// to. Every pixel case measured within 1/255 everywhere (docs/agreement.md); this keeps one
// more step of headroom away from edges for a CPU on which LLVM fuses llvmpipe's arithmetic
// differently, and stays far below what the negative controls produce.
inline AgreementTolerance llvmpipeTolerance() {
    AgreementTolerance t;
    t.minWithinOnePercent = 99.95;
    t.maxDifferenceAwayFromEdges = 2;
    t.maxCoverageMismatchPercent = 0.01;
    t.maxCoverageMismatchAwayFromEdges = 0;
    return t;
}

// Empty when the agreement is within the tolerance, else what is not.
std::string checkAgreement(const Agreement& agreement, const AgreementTolerance& tolerance);

} // namespace shadelab
