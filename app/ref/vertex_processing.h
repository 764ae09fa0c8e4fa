#pragma once
// Stage 1, vertex processing: what flat.vert, gouraud.vert and phong.vert compute per vertex,
// with the same uniforms (uMVMatrix, uPMatrix, uNMatrix), the same mesh layout per mode and
// NormalSource as gpu::Renderer, and the same varyings. Templated on the scalar: double uses
// the double matrices of the Frame, float the float matrices the GPU is given.
// Does not model: skinning and morph targets (the loader warns and draws the bind pose and the
// base mesh); attributes beyond position, normal, the material's one TEXCOORD_n, COLOR_0 and
// flat's face centroid and normal; averaged or face normals unless Frame::normals asks; texture
// coordinates for an untextured draw; point size, transform feedback; the order of llvmpipe's
// float operations from the vertex shader to the window position (one-step differences,
// docs/reference.md "Not matched").
#include <array>
#include <cstdint>
#include <vector>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::ref {

inline constexpr int kMaxVaryings = 12; // 3 + 3 (Phong) + 2 (texcoord) + 4 (colour)

// Where each smooth varying lives in ClipVertex::varyings; -1 when the draw has none.
struct VaryingLayout {
    int count = 0;
    int lightWeighting = -1; // Gouraud: vLightWeighting
    int normalEye = -1;      // Phong: vNormalEye
    int positionEye = -1;    // Phong: vPositionEye3
    int texcoord = -1;       // vTextureCoordinates
    int color = -1;          // vVertexColor
};

template <typename T> struct ClipVertex {
    glm::vec<4, T> positionClip{0}; // gl_Position
    std::array<T, kMaxVaryings> varyings{};
};

template <typename T> struct VertexStageOutput {
    VaryingLayout layout;
    std::vector<ClipVertex<T>> vertices;
    std::vector<std::uint32_t> indices;             // three per triangle, mesh winding
    std::vector<glm::vec<3, T>> flatLightWeighting; // flat: one per triangle
};

// Runs the vertex stage of frame.mode over one instance of a mesh.
template <typename T>
VertexStageOutput<T> processVertices(const Mesh& mesh, const Material& material, const Frame& frame,
                                     const InstanceMatrices& matrices);

} // namespace shadelab::ref
