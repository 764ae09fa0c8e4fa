#pragma once
// The fragment stage of the three modes (flat.frag, gouraud.frag, phong.frag) on interpolated
// varyings, with the one lighting function (shading/lighting.h) and the one material function
// (shading/surface.h, surface.glsl's sampleTexelColor()). Read it beside the shaders.
// Does not model: llvmpipe's pow and normalize to the last bit (isolated one-step pixels in
// Phong, docs/reference.md "Not matched"); glTF material beyond the lecture's model (no
// metallic-roughness, normal, occlusion or emissive textures: k_a = k_d = k_s = the texel
// colour); a discard other than MASK's cutoff; a renormalised Phong normal (the lecture's
// shader does not renormalise it either).
#include <optional>

#include "ref/vertex_processing.h"
#include "shading/lighting.h"
#include "shading/surface.h"

namespace shadelab::ref {

template <typename T> struct FragmentInput {
    const T* varyings = nullptr;                // interpolated, VaryingLayout order
    glm::vec<3, T> flatLightWeighting{0};       // flat: the triangle's value
    std::optional<glm::vec<4, T>> textureColor; // texture(uSampler, uv), when textured
};

template <typename T>
std::optional<glm::vec<4, T>> shadeFragment(const Frame& frame, const Material& material,
                                            const VaryingLayout& layout,
                                            const FragmentInput<T>& in) {
    using V3 = glm::vec<3, T>;
    using V4 = glm::vec<4, T>;
    V3 lightWeighting(0);
    switch (frame.mode) {
    case ShadingMode::Flat:
        lightWeighting = in.flatLightWeighting;
        break; // flat in
    case ShadingMode::Gouraud: {
        const T* l = in.varyings + layout.lightWeighting;
        lightWeighting = V3(l[0], l[1], l[2]);
        break;
    }
    case ShadingMode::Phong: {
        // phong.frag: the interpolated normal is used as it arrives, not renormalised (unless
        // the frame asks: fragmentNormal).
        const T* n = in.varyings + layout.normalEye;
        const T* p = in.varyings + layout.positionEye;
        const V3 vNormalEye(n[0], n[1], n[2]);
        const V3 vPositionEye3(p[0], p[1], p[2]);
        lightWeighting =
            phongLightWeighting(vPositionEye3, fragmentNormal(vNormalEye, frame), frame);
        break;
    }
    }
    std::optional<V4> vertexColor;
    if (layout.color >= 0)
        vertexColor = V4(in.varyings[layout.color], in.varyings[layout.color + 1],
                         in.varyings[layout.color + 2], in.varyings[layout.color + 3]);
    const std::optional<V4> texelColor = sampleTexelColor(material, in.textureColor, vertexColor);
    if (!texelColor) return std::nullopt;
    return V4(lightWeighting * V3(*texelColor), texelColor->a);
}

} // namespace shadelab::ref
