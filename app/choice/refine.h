#pragma once
// --mode auto's measured refinement (docs/auto.md): the subdivision levels at which Gouraud
// shading of one instance stays within E steps of the lecture's Phong shading of the same
// mesh, found by rendering, measuring and cutting finer only the triangles over budget.
#include <cstddef>
#include <functional>
#include <vector>

#include "ref/reference_renderer.h"
#include "scene/scene.h"
#include "shading/drawing_choice.h"
#include "shading/frame.h"

namespace shadelab::choice {

// Draws a scene on the backend being chosen for (the same backend draws the Phong reference).
using DrawScene = std::function<Image(const Scene&, const Frame&)>;

// The all-Phong image of the scene on that backend, and which instance and triangle drew each
// of its pixels (the CPU reference's RefOptions::sources).
struct PhongReference {
    Image image;
    std::vector<ref::PixelSource> sources;
};
PhongReference phongReference(const Scene& scene, const Frame& phongFrame, const DrawScene& draw);

// One candidate drawing of one instance, measured against the Phong reference with every other
// instance in Phong: the largest channel difference over the pixels the instance covers in
// both images, the pixels it covers in only one, and per triangle of its mesh the largest
// difference of the pixels that triangle drew in the reference.
struct Measurement {
    int largest = 0;
    std::size_t coveredInOneOnly = 0;
    std::size_t pixels = 0;    // the instance's pixels in the reference
    std::size_t triangles = 0; // the candidate draws (after subdivision)
    std::vector<int> largestPerTriangle;
};
Measurement measure(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                    const DrawingChoice& candidate, const PhongReference& reference, const DrawScene& draw);

// Gouraud levels for `instance` within `budget` steps: from the mesh as it is, the levels of
// the triangles over budget are doubled (their edges agree, scene/subdivision.h) and measured
// again, up to kMaxSubdivisionLevel. `withinBudget` is false when the finest levels still miss
// it (Phong is then the only drawing within budget).
struct Refinement {
    DrawingChoice choice;
    Measurement measurement;
    bool withinBudget = false;
    int rounds = 0; // candidates drawn and measured
};
Refinement refineGouraud(const Scene& scene, const Frame& phongFrame, std::size_t instance, int budget,
                         const PhongReference& reference, const DrawScene& draw);

} // namespace shadelab::choice
