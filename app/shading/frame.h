#pragma once
// A Frame is a RenderSettings resolved against a Scene: everything a renderer needs for one
// image, in eye space, with the matrices composed in double. The GPU renderer and the CPU
// reference both draw a Frame, so they cannot disagree about the camera or the lights.
#include <vector>

#include "scene/scene.h"
#include "shading/settings.h"

namespace shadelab {

// One light as the shaders see it (the lecture's uniforms, one array entry per light).
struct LightEye {
    vec4 position; // uLightPosition: w = 1 a point in eye space; w = 0 the direction
                   // *towards* a directional light
    vec3 diffuse;  // uDiffuseLightColor
    vec3 specular; // uSpecularLightColor
    bool spot = false;
    vec3 spotDirection{0.0f, 0.0f, -1.0f}; // where a spot light shines, eye space
    float spotScale = 0.0f;                // KHR_lights_punctual's cone falloff:
    float spotOffset = 1.0f;               //   clamp(dot(-L, dir) * scale + offset, 0, 1)^2
};

struct Frame {
    int width = 0;
    int height = 0;
    ShadingMode mode = ShadingMode::Phong;
    // Per instance (by its index in Scene::instances), the mode it is drawn in, for a choice
    // per primitive (`--mode auto`, docs/auto.md); empty: every instance in `mode`.
    std::vector<ShadingMode> instanceModes;
    NormalSource normals = NormalSource::File;
    Precision precision = Precision::Highp;
    Interpolation interpolation = Interpolation::Perspective;

    dmat4 eyeFromWorld{1.0}; // the view matrix
    dmat4 clipFromEye{1.0};  // the lecture's uPMatrix
    double znear = 0.1, zfar = 100.0;

    vec3 ambient{0.1f}; // uAmbientLightColor
    std::vector<LightEye> lights;
    float shininess = 32.0f;
    vec4 background{0.0f};

    // Guards (shaders/lighting.glsl, docs/extremes.md). specularGuard: no specular where
    // N.L <= 0 (SPECULAR_GUARD; off: the lecture's behaviour). undefinedGuards = false removes
    // the guards of pow(0, 0) and normalize(0) (LECTURE_UNGUARDED; tests only).
    bool specularGuard = false;
    bool undefinedGuards = true;
    // The lecture's experiments (shaders/lighting.glsl): renormalizeNormal, Phong's interpolated
    // normal normalised before lighting (RENORMALIZE_NORMAL; off: the lecture's code); the terms
    // summed (NO_AMBIENT, NO_DIFFUSE, NO_SPECULAR when off).
    bool renormalizeNormal = false;
    bool ambientTerm = true, diffuseTerm = true, specularTerm = true;
    bool allLightTerms() const { return ambientTerm && diffuseTerm && specularTerm; }
    // GL_DEPTH_COMPONENT32F instead of GL_DEPTH_COMPONENT24 (both renderers).
    bool floatDepth = false;
};

// Throws Error for settings the scene cannot satisfy (e.g. --camera out of range).
Frame resolveFrame(const Scene& scene, const RenderSettings& settings);

// The frame's one light as `count` lights in a ring about the view axis through the scene's
// centre, each with 1/count of its diffuse (the same specular): the bench's lights study and
// `--lights N`. A frame with several lights of its own is left as it is.
void lightsInARing(Frame& frame, const Scene& scene, int count);

// Per instance: the lecture's uMVMatrix and uNMatrix, composed in double.
struct InstanceMatrices {
    dmat4 eyeFromModel;       // uMVMatrix
    dmat3 normalEyeFromModel; // uNMatrix
    bool mirrored;            // det < 0: the winding flips, so front faces are clockwise
};
InstanceMatrices instanceMatrices(const Frame& frame, const Instance& instance);

} // namespace shadelab
