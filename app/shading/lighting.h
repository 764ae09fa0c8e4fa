#pragma once
// The lecture's Phong lighting model in C++: shaders/lighting.glsl line for line, with the same
// names, so the two can be read side by side. Templated on the scalar so the CPU side can
// evaluate it in double (accurate) or float (as highp GLSL does). Like the shader, it copies
// the lecture's open cases (see shaders/lighting.glsl): specular even when N.L < 0, no
// renormalisation of the normal it is given, pow(0, 0) as the C library defines it (1).
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "shading/frame.h"

namespace shadelab {

template <typename T>
glm::vec<3, T> phongLightWeighting(const glm::vec<3, T>& positionEye3,
                                   const glm::vec<3, T>& normalEye, const Frame& frame) {
    using V3 = glm::vec<3, T>;
    const V3 viewVectorEye = -glm::normalize(positionEye3);
    V3 weighting = V3(frame.ambient);
    for (const LightEye& light : frame.lights) {
        const V3 lightPosition = V3(glm::vec<3, T>(light.position));
        const V3 vectorToLightSource =
            glm::normalize(lightPosition - positionEye3 * static_cast<T>(light.position.w));
        const T diffuseLightWeighting = std::max(glm::dot(normalEye, vectorToLightSource), T(0));
        const V3 reflectionVector = glm::normalize(glm::reflect(-vectorToLightSource, normalEye));
        const T rdotv = std::max(glm::dot(reflectionVector, viewVectorEye), T(0));
        const T specularLightWeighting = std::pow(rdotv, static_cast<T>(frame.shininess));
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
