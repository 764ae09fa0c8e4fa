#pragma once
// The lecture's Phong lighting model in C++: shaders/lighting.glsl line for line, with the same
// names, so the two can be read side by side. One function for every CPU path: it is written
// against a vector type V3 and the functions GLSL has (dot, normalize, reflect, max, pow,
// clamp, isinf), found by argument-dependent lookup, so glm's vectors evaluate it in double
// (accurate) or float (as highp GLSL does), and ref/half.h's Half3 in IEEE half with Mesa's
// operation order (as a mediump GPU does). Like the shader, it copies the lecture's open cases
// (see shaders/lighting.glsl): specular even when N.L < 0 (unless frame.specularGuard,
// SPECULAR_GUARD), no renormalisation of the normal it is given; and the same guards where the
// lecture's formula is undefined (pow(0, 0), normalize of a zero, NaN or Inf vector), which
// change nothing where it is defined (docs/extremes.md). The lecture's experiments are the
// frame's too: a term left out (frame.ambientTerm ...) adds nothing, and fragmentNormal()
// renormalises Phong's normal where frame.renormalizeNormal asks.
// frame.undefinedGuards = false is LECTURE_UNGUARDED (tests only).
//
// What V3 must offer: V3(vec3) and V3(S) (S = the scalar dot returns), S(float), + - * between
// vectors, vector * S, unary minus; and dot, normalize, reflect on V3, max, pow, clamp, isinf
// on S, in V3's (or S's) namespace or std's.
#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/glm.hpp>

#include "shading/frame.h"

namespace shadelab {

// The scalar of a lighting vector type: double for dvec3, float for vec3, Half for Half3.
template <typename V3> using LightingScalar = decltype(dot(std::declval<V3>(), std::declval<V3>()));

// lighting.glsl's usableDirection(): normalize(v) is defined (non-zero, finite length).
template <typename V3> bool usableDirection(const V3& v, const Frame& frame) {
    using S = LightingScalar<V3>;
    using std::isinf;
    if (!frame.undefinedGuards) return true;
    const S lengthSquared = dot(v, v);
    return lengthSquared > S(0.0f) && !isinf(lengthSquared);
}

// lighting.glsl's fragmentNormal(): Phong's interpolated normal as the lighting takes it, used
// as it arrives (the lecture), or made unit length where that is defined (renormalizeNormal,
// the lecture's "why normalise?").
template <typename V3> V3 fragmentNormal(const V3& normalEye, const Frame& frame) {
    if (!frame.renormalizeNormal || !usableDirection(normalEye, frame)) return normalEye;
    return normalize(normalEye);
}

template <typename V3>
V3 phongLightWeighting(const V3& positionEye3, const V3& normalEye, const Frame& frame) {
    using S = LightingScalar<V3>;
    using std::clamp, std::max, std::pow;
    const S zero(0.0f);
    V3 weighting = frame.ambientTerm ? V3(frame.ambient) : V3(zero);
    if (!usableDirection(normalEye, frame)) return weighting; // no normal: ambient only
    const bool eyeAtPoint = !usableDirection(positionEye3, frame);
    const V3 viewVectorEye = eyeAtPoint ? V3(zero) : -normalize(positionEye3);
    const S shininess(frame.shininess);
    for (const LightEye& light : frame.lights) {
        const V3 toLight = V3(vec3(light.position)) - positionEye3 * S(light.position.w);
        if (!usableDirection(toLight, frame)) continue; // the light is at the point
        const V3 vectorToLightSource = normalize(toLight);
        S diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), zero);
        const V3 reflected = reflect(-vectorToLightSource, normalEye);
        S rdotv = zero;
        if (usableDirection(reflected, frame)) {
            const V3 reflectionVector = normalize(reflected);
            rdotv = max(dot(reflectionVector, viewVectorEye), zero);
        }
        S specularLightWeighting =
            frame.undefinedGuards && !(rdotv > zero) ? zero : pow(rdotv, shininess);
        if (frame.specularGuard && !(diffuseLightWeighting > zero))
            specularLightWeighting = zero; // light behind the surface
        if (!frame.specularTerm) specularLightWeighting = zero;
        if (!frame.diffuseTerm) diffuseLightWeighting = zero;
        V3 lightI =
            V3(light.diffuse) * diffuseLightWeighting + V3(light.specular) * specularLightWeighting;
        if (light.spot) {
            const S cone =
                clamp(dot(V3(light.spotDirection), -vectorToLightSource) * S(light.spotScale) +
                          S(light.spotOffset),
                      zero, S(1.0f));
            lightI = lightI * (cone * cone);
        }
        weighting = weighting + lightI;
    }
    return weighting;
}

} // namespace shadelab
