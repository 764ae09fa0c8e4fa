// Shader specialisation: the #defines a variant generates, #include expansion and the mapping
// of driver log lines back to files.
#include <gtest/gtest.h>

#include "gpu/shader_variant.h"

namespace shadelab::gpu {
namespace {

TEST(ShaderVariant, DefinesOnlyWhatTheDrawNeeds) {
    ShaderVariant plain;
    const std::string defines = plain.defines();
    EXPECT_NE(defines.find("#define NUM_LIGHTS 1\n"), std::string::npos);
    EXPECT_NE(defines.find("#define FRAGMENT_PRECISION highp\n"), std::string::npos);
    EXPECT_NE(defines.find("#define ALPHA_MODE_OPAQUE\n"), std::string::npos);
    EXPECT_EQ(defines.find("HAS_TEXTURE"), std::string::npos);
    EXPECT_EQ(defines.find("HAS_VERTEX_COLOR"), std::string::npos);
    EXPECT_EQ(defines.find("HAS_SPOT_LIGHTS"), std::string::npos);

    ShaderVariant rich;
    rich.textured = rich.vertexColors = rich.spotLights = true;
    rich.lightCount = 3;
    rich.precision = Precision::Mediump;
    rich.alphaMode = AlphaMode::Mask;
    const std::string more = rich.defines();
    EXPECT_NE(more.find("#define NUM_LIGHTS 3\n"), std::string::npos);
    EXPECT_NE(more.find("#define HAS_TEXTURE\n"), std::string::npos);
    EXPECT_NE(more.find("#define HAS_VERTEX_COLOR\n"), std::string::npos);
    EXPECT_NE(more.find("#define HAS_SPOT_LIGHTS\n"), std::string::npos);
    EXPECT_NE(more.find("#define ALPHA_MODE_MASK\n"), std::string::npos);
    EXPECT_NE(more.find("#define FRAGMENT_PRECISION mediump\n"), std::string::npos);
}

TEST(ShaderVariant, ExpandsIncludesWithLineDirectives) {
    const StageSource stage = assembleStage("phong.frag", ShaderVariant{});
    EXPECT_EQ(stage.text.rfind("#version 300 es\n", 0), 0u); // first, as GLSL ES requires
    EXPECT_EQ(stage.text.find("#include"), std::string::npos);
    EXPECT_NE(stage.text.find("vec3 phongLightWeighting("), std::string::npos);
    ASSERT_EQ(stage.files.size(), 5u);
    EXPECT_EQ(stage.files[1], "shaders/phong.frag");
    EXPECT_EQ(stage.files[2], "shaders/lighting.glsl");
    EXPECT_EQ(stage.files[3], "shaders/interpolation.frag.glsl");
    EXPECT_EQ(stage.files[4], "shaders/surface.glsl");
    EXPECT_NE(stage.text.find("#line 20001 2\n"), std::string::npos); // lighting.glsl, line 1
}

TEST(ShaderVariant, EachModeUsesItsOwnFiles) {
    EXPECT_EQ(vertexFileOf(ShadingMode::Flat), "flat.vert");
    EXPECT_EQ(fragmentFileOf(ShadingMode::Gouraud), "gouraud.frag");
    // Gouraud lights per vertex: the lighting model is in its vertex stage only.
    ShaderVariant gouraud;
    gouraud.mode = ShadingMode::Gouraud;
    EXPECT_NE(assembleStage("gouraud.vert", gouraud).text.find("phongLightWeighting("),
              std::string::npos);
    EXPECT_EQ(assembleStage("gouraud.frag", gouraud).text.find("phongLightWeighting("),
              std::string::npos);
}

TEST(ShaderVariant, TranslatesDriverLogLocationsToFiles) {
    const StageSource stage = assembleStage("phong.frag", ShaderVariant{});
    EXPECT_EQ(stage.translateLog("0:20040(12): error: `foo' undeclared"),
              "shaders/lighting.glsl:40(12): error: `foo' undeclared");
    EXPECT_EQ(stage.translateLog("ERROR: 0:10007: bad"), "ERROR: shaders/phong.frag:7: bad");
    EXPECT_EQ(stage.translateLog("0:90001(1): unknown file"), "0:90001(1): unknown file");
}

} // namespace
} // namespace shadelab::gpu
