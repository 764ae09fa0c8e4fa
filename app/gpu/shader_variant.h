#pragma once
// One specialisation of a mode's shaders for one kind of draw: which inputs it has, how many
// lights, which alpha rule, which precision. Each becomes a block of #defines in front of the
// files in shaders/, so a scene gets exactly the code it needs and no runtime branches.
#include <string>
#include <vector>

#include "scene/scene.h"
#include "shading/settings.h"

namespace shadelab::gpu {

struct ShaderVariant {
    ShadingMode mode = ShadingMode::Phong;
    bool textured = false;
    bool vertexColors = false;
    int lightCount = 1;
    bool spotLights = false;
    AlphaMode alphaMode = AlphaMode::Opaque;
    Precision precision = Precision::Highp;
    Interpolation interpolation = Interpolation::Perspective;
    bool specularGuard = false;                                       // SPECULAR_GUARD
    bool renormalizeNormal = false;                                   // RENORMALIZE_NORMAL (Phong)
    bool ambientTerm = true, diffuseTerm = true, specularTerm = true; // NO_AMBIENT ... when off
    bool undefinedGuards = true;                                      // false: LECTURE_UNGUARDED
    // NORMALS_AS_GIVEN: a subdivided mesh's normals (Mesh::normalsAsInterpolated)
    bool normalsAsGiven = false;

    std::string defines() const; // the generated #define lines
    friend bool operator==(const ShaderVariant&, const ShaderVariant&) = default;
};

// One stage's source, ready for glShaderSource, with `#include "x"` expanded. File number N
// (files[N]) is numbered from line N * kLinesPerFile + 1 by #line, so a driver's
// "0:LINE(COL)" in a log maps back to its file and line.
inline constexpr std::size_t kLinesPerFile = 10000;
struct StageSource {
    std::string text;
    std::vector<std::string> files; // "shaders/phong.frag", ...; [0] is the generated preamble
    // Rewrites "N:LINE(" in a driver log to "file:LINE(".
    std::string translateLog(const std::string& log) const;
};

StageSource assembleStage(const std::string& fileName, const ShaderVariant& variant);

std::string vertexFileOf(ShadingMode mode);   // "phong.vert", ...
std::string fragmentFileOf(ShadingMode mode); // "phong.frag", ...

// The attribute locations every program binds (glBindAttribLocation), so one vertex array
// layout serves all modes.
enum AttributeLocation : unsigned {
    kPositionLocation = 0,     // aVertexPosition
    kNormalLocation = 1,       // aVertexNormal
    kTexCoordLocation = 2,     // aTextureCoordinates
    kColorLocation = 3,        // aVertexColor
    kFaceCentroidLocation = 4, // aFaceCentroid (flat)
    kFaceNormalLocation = 5,   // aFaceNormal (flat)
};

} // namespace shadelab::gpu
