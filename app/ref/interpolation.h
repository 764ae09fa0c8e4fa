#pragma once
// Stage 6, attribute interpolation: one plane equation per value over window space, set up
// from the (unsnapped) window positions of the three vertices, evaluated at pixel centres
// (x + 0.5, y + 0.5), with llvmpipe's arithmetic (setup in lp_state_setup.c, evaluation in
// lp_bld_interp.c), so that Float mode rounds as llvmpipe does.
//  - perspective (GL's default): planes of v / w and of 1 / w; v = plane(v / w) / plane(1 / w);
//  - screen (Interpolation::Screen, the lecture's perspective distortion): planes of v itself;
//  - flat: not interpolated at all (the provoking vertex's value rides on the triangle);
//  - depth: z_w is always a plane in window space (GL's rule for depth).
// Does not model: centroid or per-sample interpolation (one sample, at the centre), polygon
// offset on depth.
#include "ref/viewport.h"

namespace shadelab::ref {

// fmaf(a, b, c) in one float rounding of the exact a * b (exact in double) plus c, rounded
// to double first: equal to fmaf but for double-rounding cases far below what matters here,
// and without a libm call per pixel on builds without -mfma.
inline float fusedMultiplyAdd(float a, float b, float c) {
    return static_cast<float>(static_cast<double>(a) * static_cast<double>(b) +
                              static_cast<double>(c));
}
inline double fusedMultiplyAdd(double a, double b, double c) { return a * b + c; }

// A value over window space: atOrigin is its value at the centre of pixel (0, 0), so the
// value at pixel (x, y) is atOrigin + dx * x + dy * y, evaluated as llvmpipe's fragment
// interpolation does: fma(dy, y, fma(dx, x, atOrigin)).
template <typename T> struct Plane {
    T atOrigin = T(0);
    T dx = T(0), dy = T(0);
    T at(int x, int y) const {
        return fusedMultiplyAdd(dy, static_cast<T>(y),
                                fusedMultiplyAdd(dx, static_cast<T>(x), atOrigin));
    }
};

// The plane through values a0, a1, a2 at three window positions, computed in the order of
// llvmpipe's triangle setup (lp_state_setup.c): differences to vertex 0, scaled by 1 / area,
// then the value carried back from vertex 0 to the centre of pixel (0, 0).
template <typename T> struct PlaneSetup {
    T dy20OverArea, dy01OverArea, dx20OverArea, dx01OverArea, x0Center, y0Center, oneOverArea;
    PlaneSetup(const glm::vec<3, T>& p0, const glm::vec<3, T>& p1, const glm::vec<3, T>& p2) {
        const T dx01 = p0.x - p1.x, dy01 = p0.y - p1.y;
        const T dx20 = p2.x - p0.x, dy20 = p2.y - p0.y;
        oneOverArea = T(1) / (dx01 * dy20 - dx20 * dy01);
        dy20OverArea = dy20 * oneOverArea;
        dy01OverArea = dy01 * oneOverArea;
        dx20OverArea = dx20 * oneOverArea;
        dx01OverArea = dx01 * oneOverArea;
        x0Center = p0.x - T(0.5);
        y0Center = p0.y - T(0.5);
    }
    Plane<T> plane(T a0, T a1, T a2) const {
        const T da01 = a0 - a1, da20 = a2 - a0;
        Plane<T> out;
        out.dx = da01 * dy20OverArea - da20 * dy01OverArea;
        out.dy = da20 * dx01OverArea - da01 * dx20OverArea;
        out.atOrigin = a0 - (out.dx * x0Center + out.dy * y0Center);
        return out;
    }
};

} // namespace shadelab::ref
