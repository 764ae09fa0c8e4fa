#pragma once
// The fragment stage of the three modes (flat.frag, gouraud.frag, phong.frag) and
// sampleTexelColor() of surface.glsl, on interpolated varyings. Read it beside the shaders.
#include <optional>

#include "ref/vertex_processing.h"
#include "shading/lighting.h"

namespace shadelab::ref {

template <typename T> struct FragmentInput {
    const T* varyings = nullptr;                // interpolated, VaryingLayout order
    glm::vec<3, T> flatLightWeighting{0};       // flat: the triangle's value
    std::optional<glm::vec<4, T>> textureColor; // texture(uSampler, uv), when textured
};

// surface.glsl: baseColorFactor x texture x COLOR_0, then alphaMode. Nothing where MASK
// discards the fragment.
template <typename T>
std::optional<glm::vec<4, T>> sampleTexelColor(const Material& material,
                                               const VaryingLayout& layout,
                                               const FragmentInput<T>& in) {
    using V4 = glm::vec<4, T>;
    V4 color = V4(material.baseColorFactor);
    if (in.textureColor) color *= *in.textureColor;
    if (layout.color >= 0)
        color *= V4(in.varyings[layout.color], in.varyings[layout.color + 1],
                    in.varyings[layout.color + 2], in.varyings[layout.color + 3]);
    if (material.alphaMode == AlphaMode::Opaque) {
        color.a = T(1);
    } else if (material.alphaMode == AlphaMode::Mask) {
        if (color.a < static_cast<T>(material.alphaCutoff)) return std::nullopt; // discard
        color.a = T(1);
    }
    return color;
}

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
        // phong.frag: the interpolated normal is used as it arrives, not renormalised.
        const T* n = in.varyings + layout.normalEye;
        const T* p = in.varyings + layout.positionEye;
        const V3 vNormalEye(n[0], n[1], n[2]);
        const V3 vPositionEye3(p[0], p[1], p[2]);
        lightWeighting = phongLightWeighting<T>(vPositionEye3, vNormalEye, frame);
        break;
    }
    }
    const std::optional<V4> texelColor = sampleTexelColor(material, layout, in);
    if (!texelColor) return std::nullopt;
    return V4(lightWeighting * V3(*texelColor), texelColor->a);
}

} // namespace shadelab::ref
