#pragma once
// What the user asked for: the render options of `shadelab render` (and of every later
// command that renders), before they are resolved against a scene. An unset optional means
// "derive it from the scene" (see shading/frame.h for the rules).
#include <optional>
#include <string>

#include "core/math.h"
#include "scene/normals.h"

namespace shadelab {

enum class ShadingMode { Flat, Gouraud, Phong };
inline constexpr ShadingMode kAllShadingModes[] = {ShadingMode::Flat, ShadingMode::Gouraud,
                                                   ShadingMode::Phong};
const char* toString(ShadingMode mode);

// The fragment shader's float precision. highp is shadelab's default: it is what the CPU
// reference computes against. mediump is the lecture's own declaration, and llvmpipe really
// evaluates it in 16-bit floats.
enum class Precision { Highp, Mediump };
const char* toString(Precision precision);

// How varyings cross a triangle: perspective-correct (GL's default), or linearly in screen
// space, the lecture's "perspective distortion" (GLES has no `noperspective`, so the GPU path
// emulates it in the shaders).
enum class Interpolation { Perspective, Screen };
const char* toString(Interpolation interpolation);
const char* toString(NormalSource source);

struct RenderSettings {
    int width = 800;
    int height = 600;
    ShadingMode mode = ShadingMode::Phong;
    NormalSource normals = NormalSource::File;
    Precision precision = Precision::Highp;
    Interpolation interpolation = Interpolation::Perspective;

    // Camera: a glTF camera of the scene, or lookAt(eye, target, up) with a perspective
    // projection; with neither, the camera frames the scene's bounding sphere.
    std::optional<int> camera;
    std::optional<dvec3> eye;
    std::optional<dvec3> target;
    // Without an eye, the camera frames the scene from this direction (from the target towards
    // the camera; shading/frame.cpp's default when unset).
    std::optional<dvec3> viewDirection;
    dvec3 up{0.0, 1.0, 0.0};
    double fovYDegrees = 45.0;
    std::optional<double> znear;
    std::optional<double> zfar;

    // Lighting: the lecture's uniforms. Any of lightPositionEye / diffuse / specular replaces
    // the scene's KHR lights with one point light.
    std::optional<vec3> lightPositionEye; // the lecture's uLightPosition
    vec3 ambient{0.1f};                   // uAmbientLightColor
    std::optional<vec3> diffuse;          // uDiffuseLightColor
    std::optional<vec3> specular;         // uSpecularLightColor
    float shininess = 32.0f;              // the lecture's `const float shininess = 32.0`
    int lights = 1; // --lights N: the one light as N in a ring (lightsInARing), 1 to 16
    vec4 background{0.1f, 0.1f, 0.1f, 1.0f};

    bool specularGuard = false; // --specular-guard: no specular where N.L <= 0
    // The lecture's experiments (view's U and C): --renormalize, Phong's interpolated normal
    // made unit length in the fragment stage; --light-terms, the reflection components summed.
    bool renormalizeNormal = false;
    bool ambientTerm = true, diffuseTerm = true, specularTerm = true;
    bool floatDepth = false; // --depth float: a 32-bit float depth buffer
};

// Defaults for the one point light when the scene brings none.
inline constexpr vec3 kDefaultDiffuse{0.7f};
inline constexpr vec3 kDefaultSpecular{0.7f};

} // namespace shadelab
