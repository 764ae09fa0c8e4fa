#pragma once
// Stage 2 (the winding decision) and stage 5 (coverage), as llvmpipe decides them
// (docs/reference.md has the measurements):
//  - window positions snap to 1/256 pixel (FIXED_ORDER 8, GL_SUBPIXEL_BITS 8), rounding to
//    nearest, after the pixel-centre offset of 0.5 is taken off, so pixel (i, j) samples at the
//    integer fixed-point position (i, j) * 256;
//  - the signed area of the snapped triangle decides the winding (positive: counter-clockwise
//    in GL's y-up window space) and drops zero-area triangles;
//  - edge functions are exact 64-bit integers; a sample exactly on an edge belongs to the
//    triangle only for left edges and for bottom edges (y up), which is llvmpipe's top-left
//    rule in its own row order (GL window row 0 first): two triangles sharing an edge cover
//    each pixel on it once.
// Does not model:
//  - multisampling: one sample, at the pixel centre;
//  - lines and points: triangles only (the loader turns strips and fans into lists; the
//    viewer's wireframe lines are drawn by GL alone);
//  - polygon offset, the scissor test;
//  - a window-system framebuffer, whose flipped rows would make the rule top-left: the rule
//    is a framebuffer object's, which the headless backends draw into.
#include <cstdint>
#include <optional>

namespace shadelab::ref {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kSubpixelOne = std::int64_t{1} << kSubpixelBits;

// Window coordinate (pixels, y up) -> fixed point with the pixel-centre offset removed.
template <typename T> std::int64_t snapToSubpixel(T windowCoordinate);

struct EdgeFunction {
    std::int64_t atOrigin = 0; // value at pixel (0, 0), the fill-rule bias included
    std::int64_t stepX = 0;    // change per pixel to the right
    std::int64_t stepY = 0;    // change per pixel up
    std::int64_t at(int x, int y) const { return atOrigin + stepX * x + stepY * y; }
};

struct CoverageSetup {
    EdgeFunction edges[3];                        // a pixel is covered where all three are > 0
    int minX = 0, minY = 0, maxX = -1, maxY = -1; // pixel bounds, inclusive, inside the target
    bool counterClockwise = true;

    bool covers(int x, int y) const {
        return edges[0].at(x, y) > 0 && edges[1].at(x, y) > 0 && edges[2].at(x, y) > 0;
    }
};

// Snapped positions of a triangle in window space; nothing for a zero-area triangle or one
// that covers no pixel centre of the width x height target.
template <typename T>
std::optional<CoverageSetup> setupCoverage(const T (&xWindow)[3], const T (&yWindow)[3], int width,
                                           int height);

} // namespace shadelab::ref
