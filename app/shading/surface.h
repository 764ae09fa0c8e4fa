#pragma once
// The material model, shaders/surface.glsl's sampleTexelColor() in C++: the surface colour the
// lecture calls texelColor is baseColorFactor x baseColorTexture x COLOR_0, each factor present
// only where the draw has it; glTF's alphaMode decides the alpha (OPAQUE: 1; MASK: discard
// below the cutoff, else 1; BLEND: kept). One function for every CPU path: written against a
// four-component type V4 (glm's dvec4 and vec4, ref/half.h's Half4), so the reference in double,
// float and half and the exact backend evaluate the same rule in the same order.
#include <optional>
#include <type_traits>
#include <utility>

#include "scene/scene.h"

namespace shadelab {

// Nothing where MASK discards the fragment. `texture` is texture(uSampler, uv) of a textured
// draw, `vertexColor` the interpolated COLOR_0 of a draw with vertex colours.
template <typename V4>
std::optional<V4> sampleTexelColor(const Material& material, const std::optional<V4>& texture,
                                   const std::optional<V4>& vertexColor) {
    using S = std::remove_cvref_t<decltype(std::declval<V4&>()[0])>;
    V4 color = V4(material.baseColorFactor);
    if (texture) color = color * *texture;
    if (vertexColor) color = color * *vertexColor;
    if (material.alphaMode == AlphaMode::Opaque) {
        color[3] = S(1.0f);
    } else if (material.alphaMode == AlphaMode::Mask) {
        if (color[3] < S(material.alphaCutoff)) return std::nullopt; // discard
        color[3] = S(1.0f);
    }
    return color;
}

} // namespace shadelab
