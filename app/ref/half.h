#pragma once
// IEEE 754 binary16 ("half") for the CPU reference's RefPrecision::Half: what a GPU that runs
// the lecture's `precision mediump float` in 16-bit floats computes (llvmpipe on Mesa 22.3
// does). A Half holds a float that is always exactly representable in binary16; every
// operation computes in float and rounds the result to half, round to nearest even, overflow
// to +-Inf, subnormals as IEEE (down to 2^-24). For +, -, *, / and sqrt this is the correctly
// rounded half result (float's 24 bits are >= 2 x 11 + 2, so the double rounding is harmless).
// pow, exp2 and log2 are float's, rounded once: a half GPU's own approximations differ.
//
// shadeFragmentHalf() is the fragment stage of fragment_shading.h with every operation in
// Half; the lighting is shading/lighting.h's one phongLightWeighting, instantiated on Half3,
// whose functions below keep the order Mesa lowers GLSL's built-ins in: dot = x*x' + y*y' + z*z'
// (one rounding per multiply and add), normalize(v) = v * inversesqrt(dot(v, v)), reflect(I, N) =
// I - (2 * dot(N, I)) * N. Uniforms and varyings are rounded to half on entry, as a mediump
// declaration makes them. docs/extremes.md measures how close this comes to llvmpipe.
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>

#include "ref/vertex_processing.h"
#include "scene/scene.h"
#include "shading/frame.h"
#include "shading/lighting.h"
#include "shading/surface.h"

namespace shadelab::ref {

// float -> nearest half (ties to even) -> float.
inline float roundToHalf(float x) {
    const std::uint32_t bits = std::bit_cast<std::uint32_t>(x);
    const std::uint32_t sign = bits & 0x80000000u;
    std::uint32_t magnitude = bits ^ sign;
    if (magnitude >= 0x7f800000u) return x; // Inf, NaN
    const float a = std::bit_cast<float>(magnitude);
    float rounded;
    if (a >= 65520.0f) { // 65504 + half an ulp: rounds to 2^16, beyond the largest half
        rounded = INFINITY;
    } else if (a < 6.103515625e-05f) { // 2^-14: subnormal halves, multiples of 2^-24
        // 0.5f's ulp is 2^-24, so the float addition rounds to that grid, ties to even.
        rounded = (a + 0.5f) - 0.5f;
    } else { // keep 10 of float's 23 mantissa bits, ties to even
        const std::uint32_t lsb = (magnitude >> 13) & 1u;
        magnitude = (magnitude + 0x0fffu + lsb) & ~0x1fffu;
        rounded = std::bit_cast<float>(magnitude);
    }
    return sign ? -rounded : rounded;
}

struct Half {
    float v = 0.0f; // always a binary16 value
    Half() = default;
    explicit Half(float x) : v(roundToHalf(x)) {}
    explicit Half(double x) : v(roundToHalf(static_cast<float>(x))) {}
    friend Half operator+(Half a, Half b) { return Half(a.v + b.v); }
    friend Half operator-(Half a, Half b) { return Half(a.v - b.v); }
    friend Half operator*(Half a, Half b) { return Half(a.v * b.v); }
    friend Half operator/(Half a, Half b) { return Half(a.v / b.v); }
    friend Half operator-(Half a) { return Half(-a.v); }
    friend bool operator>(Half a, Half b) { return a.v > b.v; }
    friend bool operator<(Half a, Half b) { return a.v < b.v; }
};
inline Half max(Half a, Half b) { return a.v < b.v ? b : a; } // GLSL max; NaN-free inputs
inline Half min(Half a, Half b) { return b.v < a.v ? b : a; }
inline Half clamp(Half x, Half lo, Half hi) { return min(max(x, lo), hi); }
inline Half inversesqrt(Half x) { return Half(1.0f / std::sqrt(x.v)); }
inline Half pow(Half x, Half y) { return Half(std::pow(x.v, y.v)); }
inline bool isinf(Half x) { return std::isinf(x.v); }

struct Half3 {
    Half x, y, z;
    Half3() = default;
    Half3(Half a, Half b, Half c) : x(a), y(b), z(c) {}
    explicit Half3(const vec3& v) : x(v.x), y(v.y), z(v.z) {}
    explicit Half3(Half s) : x(s), y(s), z(s) {}
    friend Half3 operator+(const Half3& a, const Half3& b) {
        return {a.x + b.x, a.y + b.y, a.z + b.z};
    }
    friend Half3 operator-(const Half3& a, const Half3& b) {
        return {a.x - b.x, a.y - b.y, a.z - b.z};
    }
    friend Half3 operator*(const Half3& a, const Half3& b) {
        return {a.x * b.x, a.y * b.y, a.z * b.z};
    }
    friend Half3 operator*(const Half3& a, Half s) { return {a.x * s, a.y * s, a.z * s}; }
    friend Half3 operator*(Half s, const Half3& a) { return {s * a.x, s * a.y, s * a.z}; }
    friend Half3 operator-(const Half3& a) { return {-a.x, -a.y, -a.z}; }
    vec3 toFloat() const { return {x.v, y.v, z.v}; }
};
// A colour in half: surface.glsl's sampleTexelColor() (shading/surface.h) multiplies these.
struct Half4 {
    Half c[4];
    Half4() = default;
    explicit Half4(const vec4& v) : c{Half(v.r), Half(v.g), Half(v.b), Half(v.a)} {}
    Half& operator[](int i) { return c[i]; }
    const Half& operator[](int i) const { return c[i]; }
    friend Half4 operator*(const Half4& a, const Half4& b) {
        Half4 out;
        for (int i = 0; i < 4; ++i)
            out.c[i] = a.c[i] * b.c[i];
        return out;
    }
};

inline Half dot(const Half3& a, const Half3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Half3 normalize(const Half3& v) { return v * inversesqrt(dot(v, v)); }
inline Half3 reflect(const Half3& i, const Half3& n) { return i - (Half(2.0f) * dot(n, i)) * n; }

// The fragment stage of the three modes in half (fragment_shading.h's shadeFragment, with the
// same inputs: varyings interpolated in float, rounded to half here).
struct HalfFragmentInput {
    const float* varyings = nullptr;
    vec3 flatLightWeighting{0.0f};
    std::optional<vec4> textureColor;
};

inline std::optional<vec4> shadeFragmentHalf(const Frame& frame, const Material& material,
                                             const VaryingLayout& layout,
                                             const HalfFragmentInput& in) {
    const auto varying3 = [&](int at) {
        return Half3(Half(in.varyings[at]), Half(in.varyings[at + 1]), Half(in.varyings[at + 2]));
    };
    Half3 lightWeighting;
    switch (frame.mode) {
    case ShadingMode::Flat:
        lightWeighting = Half3(in.flatLightWeighting);
        break;
    case ShadingMode::Gouraud:
        lightWeighting = varying3(layout.lightWeighting);
        break;
    case ShadingMode::Phong:
        lightWeighting = phongLightWeighting(
            varying3(layout.positionEye), fragmentNormal(varying3(layout.normalEye), frame), frame);
        break;
    }
    // surface.glsl's sampleTexelColor(), the one material function, in half.
    std::optional<Half4> texture, vertexColor;
    if (in.textureColor) texture = Half4(*in.textureColor);
    if (layout.color >= 0)
        vertexColor = Half4(vec4(in.varyings[layout.color], in.varyings[layout.color + 1],
                                 in.varyings[layout.color + 2], in.varyings[layout.color + 3]));
    const std::optional<Half4> texelColor = sampleTexelColor(material, texture, vertexColor);
    if (!texelColor) return std::nullopt;
    const Half4& color = *texelColor;
    const Half3 rgb = lightWeighting * Half3(color[0], color[1], color[2]);
    return vec4(rgb.toFloat(), color[3].v);
}

} // namespace shadelab::ref
