// The one draw plan (shading/draw_plan.h) that the GPU renderer and the reference follow, and
// the one material rule (shading/surface.h) every CPU path evaluates.
#include <gtest/gtest.h>

#include "ref/half.h"
#include "shading/draw_plan.h"
#include "shading/surface.h"

namespace shadelab {
namespace {

TEST(DrawPlan, OpaqueAndMaskedInSceneOrderThenBlended) {
    Scene scene;
    scene.materials.resize(3);
    scene.materials[0].alphaMode = AlphaMode::Blend;
    scene.materials[1].alphaMode = AlphaMode::Mask;
    scene.materials[2].baseColorTexture = 0; // textured only where the mesh has TEXCOORD_0
    scene.meshes.resize(4);
    scene.meshes[0].material = 0; // blended
    scene.meshes[1].material = 1; // masked
    scene.meshes[2].material = 2; // textured, but no texture coordinates
    scene.meshes[3].material = 2; // textured, with them, and COLOR_0
    scene.meshes[3].positions = {vec3(0.0f)};
    scene.meshes[3].texcoords[0] = {vec2(0.0f)};
    scene.meshes[3].colors = {vec4(1.0f)};
    scene.instances = {
        {0, dmat4(1.0)}, {1, dmat4(1.0)}, {2, dmat4(1.0)}, {3, dmat4(1.0)}, {0, dmat4(2.0)}};

    const std::vector<Draw> plan = planDraws(scene);
    ASSERT_EQ(plan.size(), 5u);
    const std::vector<const Instance*> order = {&scene.instances[1], &scene.instances[2],
                                                &scene.instances[3], &scene.instances[0],
                                                &scene.instances[4]};
    for (std::size_t i = 0; i < plan.size(); ++i)
        EXPECT_EQ(plan[i].instance, order[i]) << "draw " << i;
    EXPECT_FALSE(plan[0].blended);
    EXPECT_TRUE(plan[3].blended && plan[4].blended);
    EXPECT_FALSE(plan[1].textured); // the material names a texture the mesh cannot sample
    EXPECT_TRUE(plan[2].textured && plan[2].vertexColors);
    EXPECT_FALSE(plan[0].vertexColors);
}

TEST(SurfaceColor, OneRuleInDoubleAndHalf) {
    Material material;
    material.baseColorFactor = vec4(0.5f, 1.0f, 1.0f, 0.25f);
    const std::optional<dvec4> texture = dvec4(0.5, 0.5, 1.0, 1.0),
                               tint = dvec4(1.0, 0.25, 0.5, 1.0);
    // OPAQUE: factor x texture x COLOR_0, alpha 1.
    EXPECT_EQ(sampleTexelColor<dvec4>(material, texture, tint), dvec4(0.25, 0.125, 0.5, 1.0));
    // MASK: below the cutoff, discarded; at or above it, opaque. BLEND keeps the alpha.
    material.alphaMode = AlphaMode::Mask;
    EXPECT_EQ(sampleTexelColor<dvec4>(material, texture, tint), std::nullopt);
    material.alphaCutoff = 0.25f;
    EXPECT_EQ(sampleTexelColor<dvec4>(material, texture, tint)->a, 1.0);
    material.alphaMode = AlphaMode::Blend;
    EXPECT_EQ(sampleTexelColor<dvec4>(material, texture, std::nullopt),
              dvec4(0.25, 0.5, 1.0, 0.25));
    // The same function in half: each product rounded to binary16 (0.1 is not a half).
    material.baseColorFactor = vec4(0.1f, 1.0f, 1.0f, 1.0f);
    const auto half = sampleTexelColor<ref::Half4>(
        material, ref::Half4(vec4(3.0f, 1.0f, 1.0f, 1.0f)), std::nullopt);
    ASSERT_TRUE(half.has_value());
    EXPECT_EQ((*half)[0].v, ref::roundToHalf(ref::roundToHalf(0.1f) * 3.0f));
    EXPECT_NE((*half)[0].v, 0.1f * 3.0f);
}

} // namespace
} // namespace shadelab
