#pragma once
// The CPU reference pipeline (`--backend cpu`): draws a Scene as a Frame describes it, stage by
// stage as GL ES 3 on llvmpipe does, independently of any GL code, so the GPU readback can be
// checked against it. Stages, one file pair each (docs/reference.md):
//   vertex_processing  1  the vertex shaders of the three modes
//   rasterizer         2  winding and culling on the snapped window-space area
//   clipping           3  near / far planes, guard band for x and y
//   viewport           4  perspective divide, viewport and depth-range transform
//   rasterizer         5  coverage: fixed point, pixel centres, top-left rule
//   interpolation      6  perspective-correct, screen-space (affine) and flat varyings
//   texture_sampling   7  filters, mipmaps, wraps, per-quad level of detail
//   color_output       8  unorm8 and depth24 conversion, blending
//   fragment_shading      the fragment shaders and the material model
// Each stage's header says what that stage does not model. The pipeline as a whole does not
// model: multisampling, lines and points, instanced drawing (one draw per instance, as
// gpu::Renderer), a colour buffer other than GL_RGBA8 or a depth buffer other than depth24 and
// float depth (Frame::floatDepth), sorting of blended instances (drawn in scene order after the
// opaque and masked ones, as gpu::Renderer draws them).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/image.h"
#include "ref/texture_sampling.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::ref {

enum class RefPrecision { Double, Float, Half };

// What the fragments computed, counted before the conversion to unorm8 (which cannot hold a
// NaN): the testable meaning of "no NaN or Inf reaches a pixel" (docs/extremes.md).
struct RefStatistics {
    std::size_t fragments = 0;          // shaded (depth test passed)
    std::size_t nonFiniteFragments = 0; // colour with a NaN or Inf component
    std::size_t nonFiniteVertices = 0;  // vertex outputs (clip position, varyings, flat colour)
};

// Which primitive a pixel's colour came from: the instance (index in Scene::instances) and the
// triangle of its mesh that drew it last (kNoSource: nothing drawn). `--mode auto` attributes
// the differences between two images to the primitives and triangles under them with it.
inline constexpr std::uint32_t kNoSource = 0xFFFFFFFFu;
struct PixelSource {
    std::uint32_t instance = kNoSource;
    std::uint32_t triangle = kNoSource;
    friend bool operator==(const PixelSource&, const PixelSource&) = default;
};

struct RefOptions {
    // Double: the accurate side, double matrices and math. Float: the float matrices the GPU
    // receives and float math, to come as close to llvmpipe's highp as possible. Half: Float,
    // with every fragment-shader operation rounded to IEEE half (ref/half.h), as a GPU running
    // `precision mediump float` computes.
    RefPrecision precision = RefPrecision::Double;
    int threads = 0;                     // 0: std::thread::hardware_concurrency()
    RefStatistics* statistics = nullptr; // filled in when given
    // Filled in when given: one PixelSource per pixel, rows top to bottom like the Image.
    std::vector<PixelSource>* sources = nullptr;
    // The level of detail's rule (ref/texture_sampling.h): llvmpipe's, or softpipe's to hold
    // `egl:softpipe` to.
    LodRule textureLod = LodRule::Llvmpipe;
};

// Same bytes for the same input, whatever the thread count.
Image renderReference(const Scene& scene, const Frame& frame, const RefOptions& options = {});

} // namespace shadelab::ref
