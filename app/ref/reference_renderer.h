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
#include "core/image.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::ref {

enum class RefPrecision { Double, Float };

struct RefOptions {
    // Double: the accurate side, double matrices and math. Float: the float matrices the GPU
    // receives and float math, to come as close to llvmpipe's highp as possible.
    RefPrecision precision = RefPrecision::Double;
    int threads = 0; // 0: std::thread::hardware_concurrency()
};

// Same bytes for the same input, whatever the thread count.
Image renderReference(const Scene& scene, const Frame& frame, const RefOptions& options = {});

} // namespace shadelab::ref
