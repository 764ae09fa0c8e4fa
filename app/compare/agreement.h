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
    // Pixels off by more than 1 whose colour is within 1 of a neighbour's in the reference:
    // the triangle next to it drew the pixel (another rule of rasterisation), and the largest
    // difference away from edges among the pixels that are not such.
    std::size_t likeANeighbour = 0;
    int maxDifferenceAwayFromEdgesUnlikeNeighbours = 0;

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
    // A driver with another rule of rasterisation (softpipe): a pixel drawn as its neighbour
    // in the reference is, is held as a pixel at an edge.
    bool neighbourLikeAtEdges = false;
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

// softpipe (`egl:softpipe`) against the reference with softpipe's level of detail
// (ref::LodRule::Softpipe): llvmpipe's tolerance, with the pixels its float triangle setup
// gives to the triangle beside them held as edge pixels (docs/agreement.md, "softpipe").
inline AgreementTolerance softpipeTolerance() {
    AgreementTolerance t = llvmpipeTolerance();
    t.neighbourLikeAtEdges = true;
    return t;
}

// Empty when the agreement is within the tolerance, else what is not.
std::string checkAgreement(const Agreement& agreement, const AgreementTolerance& tolerance);

} // namespace shadelab
