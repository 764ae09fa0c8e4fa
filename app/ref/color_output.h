#pragma once
// Stage 8, colour output to the GL_RGBA8 colour buffer and the 24-bit depth buffer:
//  - colour: clamp to [0, 1], then round x * 255 to nearest with ties to even, computed in the
//    precision of the pipeline (float: fl(x * 255.0f), exactly what llvmpipe's conversion
//    gives; measured, docs/reference.md), so 0.5 -> 128 but 126.5 / 255 -> 126;
//  - blending: SRC_ALPHA, ONE_MINUS_SRC_ALPHA for colour and ONE, ONE_MINUS_SRC_ALPHA for
//    alpha, in llvmpipe's 8-bit integer arithmetic (measured: bit-exact on a flat-shaded blend);
//  - depth: z_w clamped to [0, 1], times 2^24 - 1, rounded to nearest; or, for a float depth
//    buffer (Frame::floatDepth), z_w clamped and rounded to float.
// Does not model: blend functions, equations or a constant colour other than the ones above
// (shadelab uses none), a depth function other than GL_LESS, the stencil test, write masks
// (but a blended draw's depth test without depth writes), logic ops, dithering, sRGB colour
// buffers. llvmpipe's conversion to depth24 is assumed round to nearest, not measured.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>

#include "core/image.h"

namespace shadelab::ref {

// Round to nearest, ties to even, for 0 <= x < 2^22: adding and taking away 2^23 (float) or
// 2^52 (double) leaves the rounded integer, without a libm call per channel.
inline float roundHalfEven(float x) { return (x + 8388608.0f) - 8388608.0f; }
inline double roundHalfEven(double x) { return (x + 4503599627370496.0) - 4503599627370496.0; }

template <typename T> std::uint8_t toUnorm8(T value) {
    if (!(value > T(0))) return 0; // NaN too
    if (value >= T(1)) return 255;
    return static_cast<std::uint8_t>(roundHalfEven(value * T(255)));
}

template <typename T> std::uint32_t toDepth24(T zWindow) {
    if (!(zWindow > T(0))) return 0;
    if (zWindow >= T(1)) return 16777215u;
    return static_cast<std::uint32_t>(roundHalfEven(static_cast<double>(zWindow) * 16777215.0));
}

// GL_DEPTH_COMPONENT32F: z_w clamped to [0, 1] and rounded to float, stored as its bits
// (which order like the values for non-negative floats, so one GL_LESS on uint32 serves both).
template <typename T> std::uint32_t toDepthFloat(T zWindow) {
    const float z = zWindow > T(0) ? (zWindow < T(1) ? static_cast<float>(zWindow) : 1.0f) : 0.0f;
    std::uint32_t bits;
    std::memcpy(&bits, &z, sizeof bits);
    return bits;
}

template <typename T> Rgba8 writeColor(const glm::vec<4, T>& color) {
    return {toUnorm8(color.r), toUnorm8(color.g), toUnorm8(color.b), toUnorm8(color.a)};
}

// a * b / 255 rounded to nearest, in integers.
inline int mulUnorm8(int a, int b) {
    const int t = a * b + 128;
    return (t + (t >> 8)) >> 8;
}

// llvmpipe blends an RGBA8 target in 8-bit integers: the source is converted to unorm8 first,
// each product rounded, the sum saturated.
template <typename T> Rgba8 blendColor(const glm::vec<4, T>& source, Rgba8 destination) {
    const Rgba8 s = writeColor(source);
    const int oneMinusAlpha = 255 - s.a;
    const auto channel = [&](std::uint8_t src, std::uint8_t dst) {
        return static_cast<std::uint8_t>(
            std::min(255, mulUnorm8(src, s.a) + mulUnorm8(dst, oneMinusAlpha)));
    };
    return {
        channel(s.r, destination.r), channel(s.g, destination.g), channel(s.b, destination.b),
        static_cast<std::uint8_t>(std::min(255, s.a + mulUnorm8(destination.a, oneMinusAlpha)))};
}

} // namespace shadelab::ref
