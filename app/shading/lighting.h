#pragma once
// The lecture's Phong lighting model in C++: shaders/lighting.glsl line for line, with the same
// names, so the two can be read side by side. Templated on the scalar so the CPU side can
// evaluate it in double (accurate) or float (as highp GLSL does). Like the shader, it copies
// the lecture's open cases (see shaders/lighting.glsl): specular even when N.L < 0 (unless
// frame.specularGuard, SPECULAR_GUARD), no renormalisation of the normal it is given; and the
// same guards where the lecture's formula is undefined (pow(0, 0), normalize of a zero, NaN or
// Inf vector), which change nothing where it is defined (docs/extremes.md).
// frame.undefinedGuards = false is LECTURE_UNGUARDED (tests only).
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "shading/frame.h"

namespace shadelab {

// lighting.glsl's usableDirection(): normalize(v) is defined (non-zero, finite length).
template <typename T> bool usableDirection(const glm::vec<3, T>& v, const Frame& frame) {
    if (!frame.undefinedGuards) return true;
    const T lengthSquared = glm::dot(v, v);
    return lengthSquared > T(0) && !std::isinf(lengthSquared);
}

template <typename T>
glm::vec<3, T> phongLightWeighting(const glm::vec<3, T>& positionEye3,
                                   const glm::vec<3, T>& normalEye, const Frame& frame) {
    using V3 = glm::vec<3, T>;
    V3 weighting = V3(frame.ambient);
    if (!usableDirection(normalEye, frame)) return weighting; // no normal: ambient only
    const bool eyeAtPoint = !usableDirection(positionEye3, frame);
    const V3 viewVectorEye = eyeAtPoint ? V3(0) : -glm::normalize(positionEye3);
    for (const LightEye& light : frame.lights) {
        const V3 lightPosition = V3(glm::vec<3, T>(light.position));
        const V3 toLight = lightPosition - positionEye3 * static_cast<T>(light.position.w);
        if (!usableDirection(toLight, frame)) continue; // the light is at the point
        const V3 vectorToLightSource = glm::normalize(toLight);
        const T diffuseLightWeighting = std::max(glm::dot(normalEye, vectorToLightSource), T(0));
        const V3 reflected = glm::reflect(-vectorToLightSource, normalEye);
        T rdotv = T(0);
        if (usableDirection(reflected, frame)) {
            const V3 reflectionVector = glm::normalize(reflected);
            rdotv = std::max(glm::dot(reflectionVector, viewVectorEye), T(0));
        }
        T specularLightWeighting = frame.undefinedGuards && !(rdotv > T(0))
                                       ? T(0)
                                       : std::pow(rdotv, static_cast<T>(frame.shininess));
        if (frame.specularGuard && !(diffuseLightWeighting > T(0)))
            specularLightWeighting = T(0); // light behind the surface
        V3 lightI = V3(light.diffuse) * diffuseLightWeighting +
                    V3(light.specular) * specularLightWeighting;
        if (light.spot) {
            const T cone = std::clamp(glm::dot(V3(light.spotDirection), -vectorToLightSource) *
                                              static_cast<T>(light.spotScale) +
                                          static_cast<T>(light.spotOffset),
                                      T(0), T(1));
            lightI *= cone * cone;
        }
        weighting += lightI;
    }
    return weighting;
}

} // namespace shadelab
