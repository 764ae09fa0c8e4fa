#pragma once
// Where a primitive lands in the window, counted before anything is bounded or drawn: its
// front faces' screen area, and its model-space box and that box's window rectangle (what
// `--mode auto`'s prediction checks first: choice/predict.h).
#include <cstddef>

#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::choice {

// The pixels the primitive's front faces (both faces when double-sided) cover at most, from
// their screen-space areas (no occlusion, no clipping), at most the image's.
std::size_t predictedPixels(const Scene& scene, const Mesh& mesh, const Instance& instance,
                            const Frame& frame);

// A mesh's bounding box in model space (and what its vertices cost the vertex shader, which
// no camera changes), and the pixels of its window rectangle drawn as
// `instance` in `frame` (its eight corners', clipped to the image; the whole image where a
// corner is behind the eye): at least what the primitive can cover.
struct ModelBox {
    dvec3 low{0.0}, high{0.0};
    bool empty = true;
    double vertexRuns = 0.0; // the vertex shader's runs over the mesh (choice::vertexShaderRuns)
};
ModelBox modelBox(const Mesh& mesh);
std::size_t boxPixels(const ModelBox& box, const Instance& instance, const Frame& frame);

} // namespace shadelab::choice
