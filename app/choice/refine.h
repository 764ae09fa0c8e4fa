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

// The frame every measurement draws: `frame` in Phong (no per-instance modes), cleared to
// alpha 0 so that coverage is alpha > 0 whatever the colours (a texel may equal the clear
// colour). Differences between drawings do not depend on the clear colour, blended ones
// included: both blend the same alpha over the same background.
Frame measuringFrame(const Frame& frame);

// The all-Phong image of the scene on that backend (drawn in measuringFrame), and which instance
// and triangle drew each of its pixels (the CPU reference's RefOptions::sources).
struct PhongReference {
    Image image;
    std::vector<ref::PixelSource> sources;
    std::vector<std::size_t> pixelsOf; // per instance, the pixels it drew
};
PhongReference phongReference(const Scene& scene, const Frame& phongFrame, const DrawScene& draw);

// A drawing measured against the Phong reference: the largest channel difference over the
// pixels the instance covers in both images, the pixels it covers in the reference only, the
// instance's pixels and triangles drawn, and per triangle of its mesh the largest difference
// of the pixels that triangle drew in the reference.
struct Measurement {
    int largest = 0;
    std::size_t coveredInOneOnly = 0;
    std::size_t pixels = 0;    // the instance's pixels in the reference
    std::size_t triangles = 0; // the candidate draws (after subdivision)
    std::vector<int> largestPerTriangle;
};

// Every instance drawn as `choices` says (one per instance), in one image, each measured over
// the pixels the reference gave it (the primitives do not overlap there, so one image measures
// them all). `extraCoverage`, if given, gets the pixels the reference leaves empty that the
// image covers. Drawn in measuringFrame(phongFrame).
std::vector<Measurement> measureAll(const Scene& scene, const Frame& phongFrame,
                                    const std::vector<DrawingChoice>& choices,
                                    const PhongReference& reference, const DrawScene& draw,
                                    std::size_t* extraCoverage = nullptr);

// One candidate for one instance, every other instance in Phong.
Measurement measure(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                    const DrawingChoice& candidate, const PhongReference& reference,
                    const DrawScene& draw);

// Gouraud levels within `budget` steps: from the mesh as it is, the levels of the triangles
// over budget are doubled (their edges agree, scene/subdivision.h) and measured again, up to
// kMaxSubdivisionLevel. `withinBudget` is false when the finest levels still miss it, or when
// the next levels would reach `stopAtTriangles` (the refinement can no longer pay off).
struct Refinement {
    DrawingChoice choice;
    Measurement measurement;
    bool withinBudget = false;
    int rounds = 0; // candidates drawn and measured
};
struct RefineRequest {
    std::size_t instance = 0;
    std::size_t stopAtTriangles = 0; // 0: no limit but the levels'
};
// All requests refined together, one image per round (instances not asked for, and those done,
// are drawn in Phong). A result per request, in order.
std::vector<Refinement> refineGouraudAll(const Scene& scene, const Frame& phongFrame,
                                         const std::vector<RefineRequest>& requests, int budget,
                                         const PhongReference& reference, const DrawScene& draw);
Refinement refineGouraud(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                         int budget, const PhongReference& reference, const DrawScene& draw);

} // namespace shadelab::choice
