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
// Half, in the order Mesa lowers GLSL's built-ins: dot = x*x' + y*y' + z*z' (one rounding per
// multiply and add), normalize(v) = v * inversesqrt(dot(v, v)), reflect(I, N) =
// I - (2 * dot(N, I)) * N. Uniforms and varyings are rounded to half on entry, as a mediump
// declaration makes them. docs/extremes.md measures how close this comes to llvmpipe.
#include <bit>
#include <cmath>
#include <cstdint>
#include <optional>

#include "ref/vertex_processing.h"
#include "scene/scene.h"
#include "shading/frame.h"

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
    friend Half3 operator+(const Half3& a, const Half3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
    friend Half3 operator-(const Half3& a, const Half3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
    friend Half3 operator*(const Half3& a, const Half3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
    friend Half3 operator*(const Half3& a, Half s) { return {a.x * s, a.y * s, a.z * s}; }
    friend Half3 operator*(Half s, const Half3& a) { return {s * a.x, s * a.y, s * a.z}; }
    friend Half3 operator-(const Half3& a) { return {-a.x, -a.y, -a.z}; }
    vec3 toFloat() const { return {x.v, y.v, z.v}; }
};
inline Half dot(const Half3& a, const Half3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Half3 normalize(const Half3& v) { return v * inversesqrt(dot(v, v)); }
inline Half3 reflect(const Half3& i, const Half3& n) { return i - (Half(2.0f) * dot(n, i)) * n; }

// lighting.glsl's usableDirection() and phongLightWeighting() in half, line for line.
inline bool usableDirection(const Half3& v, const Frame& frame) {
    if (!frame.undefinedGuards) return true;
    const Half lengthSquared = dot(v, v);
    return lengthSquared > Half(0.0f) && !isinf(lengthSquared);
}

inline Half3 phongLightWeightingHalf(const Half3& positionEye3, const Half3& normalEye,
                                     const Frame& frame) {
    const Half zero(0.0f);
    Half3 weighting(frame.ambient);
    if (!usableDirection(normalEye, frame)) return weighting;
    const bool eyeAtPoint = !usableDirection(positionEye3, frame);
    const Half3 viewVectorEye = eyeAtPoint ? Half3(zero) : -normalize(positionEye3);
    const Half shininess(frame.shininess);
    for (const LightEye& light : frame.lights) {
        const Half3 toLight =
            Half3(vec3(light.position)) - positionEye3 * Half(light.position.w);
        if (!usableDirection(toLight, frame)) continue;
        const Half3 vectorToLightSource = normalize(toLight);
        const Half diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), zero);
        const Half3 reflected = reflect(-vectorToLightSource, normalEye);
        Half rdotv = zero;
        if (usableDirection(reflected, frame))
            rdotv = max(dot(normalize(reflected), viewVectorEye), zero);
        Half specularLightWeighting =
            frame.undefinedGuards && !(rdotv > zero) ? zero : pow(rdotv, shininess);
        if (frame.specularGuard && !(diffuseLightWeighting > zero)) specularLightWeighting = zero;
        Half3 lightI = Half3(light.diffuse) * diffuseLightWeighting +
                       Half3(light.specular) * specularLightWeighting;
        if (light.spot) {
            const Half cone =
                clamp(dot(Half3(light.spotDirection), -vectorToLightSource) * Half(light.spotScale) +
                          Half(light.spotOffset),
                      zero, Half(1.0f));
            lightI = lightI * (cone * cone);
        }
        weighting = weighting + lightI;
    }
    return weighting;
}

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
    case ShadingMode::Flat: lightWeighting = Half3(in.flatLightWeighting); break;
    case ShadingMode::Gouraud: lightWeighting = varying3(layout.lightWeighting); break;
    case ShadingMode::Phong:
        lightWeighting = phongLightWeightingHalf(varying3(layout.positionEye),
                                                 varying3(layout.normalEye), frame);
        break;
    }
    // surface.glsl's sampleTexelColor() in half.
    Half color[4] = {Half(material.baseColorFactor.r), Half(material.baseColorFactor.g),
                     Half(material.baseColorFactor.b), Half(material.baseColorFactor.a)};
    if (in.textureColor)
        for (int c = 0; c < 4; ++c) color[c] = color[c] * Half((*in.textureColor)[c]);
    if (layout.color >= 0)
        for (int c = 0; c < 4; ++c) color[c] = color[c] * Half(in.varyings[layout.color + c]);
    if (material.alphaMode == AlphaMode::Opaque) {
        color[3] = Half(1.0f);
    } else if (material.alphaMode == AlphaMode::Mask) {
        if (color[3] < Half(material.alphaCutoff)) return std::nullopt;
        color[3] = Half(1.0f);
    }
    const Half3 rgb = lightWeighting * Half3(color[0], color[1], color[2]);
    return vec4(rgb.toFloat(), color[3].v);
}

} // namespace shadelab::ref
