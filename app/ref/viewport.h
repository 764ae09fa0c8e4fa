#pragma once
// Stage 4, the perspective divide and the viewport transform (glViewport(0, 0, w, h),
// glDepthRange(0, 1)): x_w = x_ndc * w/2 + w/2, y_w = y_ndc * h/2 + h/2, z_w = z_ndc / 2 + 1/2,
// in GL window space (y up, pixel (i, j) centred at (i + 0.5, j + 0.5)). The divide multiplies
// by 1/w_clip, as Mesa's draw module does, and keeps 1/w for perspective-correct interpolation.
// Does not model: a viewport other than the whole target, a depth range other than 0..1,
// several viewports.
#include "ref/vertex_processing.h"

namespace shadelab::ref {

template <typename T> struct WindowVertex {
    glm::vec<3, T> positionWindow{0};
    T oneOverW = T(1);
    std::array<T, kMaxVaryings> varyings{};
};

template <typename T> WindowVertex<T> toWindow(const ClipVertex<T>& vertex, int width, int height) {
    WindowVertex<T> out;
    out.oneOverW = T(1) / vertex.positionClip.w;
    const glm::vec<3, T> positionNdc = glm::vec<3, T>(vertex.positionClip) * out.oneOverW;
    const T halfWidth = static_cast<T>(width) / T(2), halfHeight = static_cast<T>(height) / T(2);
    out.positionWindow =
        glm::vec<3, T>(positionNdc.x * halfWidth + halfWidth,
                       positionNdc.y * halfHeight + halfHeight, positionNdc.z * T(0.5) + T(0.5));
    out.varyings = vertex.varyings;
    return out;
}

} // namespace shadelab::ref
