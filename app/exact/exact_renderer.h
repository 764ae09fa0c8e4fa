#pragma once
// The exact image (`--backend exact`): the ground truth the other backends are measured
// against. Per pixel it ray-casts the true surfaces of the scene's meshes (their
// AnalyticSurface, scene/analytic.h) in double precision, shades each hit with the true
// normal and the same lighting function as every backend (shading/lighting.h in double), and
// averages samplesPerAxis^2 samples on a regular grid over the pixel, so silhouettes come out
// as coverage fractions. It does not rasterise, interpolate or call GL. Slow by design.
#include <vector>

#include "core/image.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::exact {

struct ExactOptions {
    int samplesPerAxis = 4; // N x N samples per pixel
    int threads = 0;        // 0: one per hardware thread; the image does not depend on it
};

// Throws Error naming the first mesh that has no analytic surface. renderExact also throws
// Error for samplesPerAxis outside 1..64 and an empty frame. docs/exact.md has the method.
void requireAnalyticSurfaces(const Scene& scene);

// What the exact renderer knows per pixel beyond the colour, for measuring where errors fall.
// coverage and specular hold width x height values in the Image's order (row 0 at the top).
struct ExactResult {
    Image color; // RGBA8, rows top to bottom; alpha = coverage over the background's
    std::vector<float> coverage; // fraction of the pixel's samples that hit a surface, 0..1
    std::vector<float> specular; // mean over the samples of the summed specular light weighting
                                 // (Rec. 709 luminance of sum_i specular_i * pow(R.V, alpha)
                                 // at the front-most surface), 0 on misses
};

ExactResult renderExactDetailed(const Scene& scene, const Frame& frame,
                                const ExactOptions& options);
Image renderExact(const Scene& scene, const Frame& frame, const ExactOptions& options);

} // namespace shadelab::exact
