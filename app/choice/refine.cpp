#include "choice/refine.h"

#include <algorithm>

#include "compare/image_compare.h"
#include "core/error.h"
#include "scene/subdivision.h"

namespace shadelab::choice {

Frame measuringFrame(const Frame& frame) {
    Frame measuring = frame;
    measuring.mode = ShadingMode::Phong;
    measuring.instanceModes.clear();
    measuring.background = vec4(0.0f);
    return measuring;
}

PhongReference phongReference(const Scene& scene, const Frame& phongFrame, const DrawScene& draw) {
    const Frame frame = measuringFrame(phongFrame);
    PhongReference reference;
    reference.image = draw(scene, frame);
    ref::RefOptions options;
    options.sources = &reference.sources;
    ref::renderReference(scene, frame, options); // only its sources are used
    reference.pixelsOf.assign(scene.instances.size(), 0);
    for (const ref::PixelSource& source : reference.sources)
        if (source.instance < reference.pixelsOf.size()) ++reference.pixelsOf[source.instance];
    return reference;
}

std::vector<Measurement> measureAll(const Scene& scene, const Frame& phongFrame,
                                    const std::vector<DrawingChoice>& choices,
                                    const PhongReference& reference, const DrawScene& draw,
                                    std::size_t* extraCoverage) {
    Frame frame = measuringFrame(phongFrame);
    const Scene chosen = withChoices(scene, frame, choices);
    const Image image = draw(chosen, frame);
    const Image& phong = reference.image;
    if (image.width() != phong.width() || image.height() != phong.height())
        throw Error("measuring a candidate: its image is {}x{}, the reference {}x{}", image.width(),
                    image.height(), phong.width(), phong.height());
    std::vector<Measurement> measurements(scene.instances.size());
    for (std::size_t i = 0; i < measurements.size(); ++i) {
        measurements[i].triangles = chosen.meshes[chosen.instances[i].mesh].triangleCount();
        measurements[i].largestPerTriangle.assign(
            scene.meshes[scene.instances[i].mesh].triangleCount(), 0);
    }
    if (extraCoverage) *extraCoverage = 0;
    for (int y = 0; y < phong.height(); ++y)
        for (int x = 0; x < phong.width(); ++x) {
            const ref::PixelSource& source =
                reference.sources[static_cast<std::size_t>(y) * phong.width() + x];
            const bool inImage = image.at(x, y).a != 0, inPhong = phong.at(x, y).a != 0;
            if (source.instance >= measurements.size()) { // no primitive's in the reference
                if (extraCoverage && inImage != inPhong) ++*extraCoverage;
                continue;
            }
            Measurement& m = measurements[source.instance];
            ++m.pixels;
            if (inImage != inPhong) { // covered in one image only
                ++m.coveredInOneOnly;
                continue;
            }
            const int d = channelDifference(image.at(x, y), phong.at(x, y));
            m.largest = std::max(m.largest, d);
            int& worst = m.largestPerTriangle.at(source.triangle);
            worst = std::max(worst, d);
        }
    return measurements;
}

Measurement measure(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                    const DrawingChoice& candidate, const PhongReference& reference,
                    const DrawScene& draw) {
    std::vector<DrawingChoice> choices(scene.instances.size(), DrawingChoice{});
    choices.at(instance) = candidate;
    return measureAll(scene, phongFrame, choices, reference, draw).at(instance);
}

std::vector<Refinement> refineGouraudAll(const Scene& scene, const Frame& phongFrame,
                                         const std::vector<RefineRequest>& requests, int budget,
                                         const PhongReference& reference, const DrawScene& draw) {
    std::vector<Refinement> results(requests.size());
    std::vector<bool> active(requests.size(), true);
    for (std::size_t r = 0; r < requests.size(); ++r) {
        const Mesh& mesh = scene.meshes.at(scene.instances.at(requests[r].instance).mesh);
        results[r].choice = {ShadingMode::Gouraud, std::vector<int>(mesh.triangleCount(), 1)};
    }
    for (;;) {
        std::vector<DrawingChoice> choices(scene.instances.size(), DrawingChoice{});
        bool any = false;
        for (std::size_t r = 0; r < requests.size(); ++r)
            if (active[r]) {
                choices[requests[r].instance] = results[r].choice;
                any = true;
            }
        if (!any) return results;
        const std::vector<Measurement> measured =
            measureAll(scene, phongFrame, choices, reference, draw);
        for (std::size_t r = 0; r < requests.size(); ++r) {
            if (!active[r]) continue;
            Refinement& result = results[r];
            ++result.rounds;
            result.measurement = measured[requests[r].instance];
            if (result.measurement.largest <= budget) {
                result.withinBudget = true;
                active[r] = false;
                continue;
            }
            // The next levels: the triangles over budget cut twice as finely.
            std::vector<int> next = result.choice.levels;
            bool finer = false;
            // triangles, each cut by its own level (the edges may add some)
            std::size_t estimate = 0;
            for (std::size_t t = 0; t < next.size(); ++t) {
                if (result.measurement.largestPerTriangle[t] > budget &&
                    next[t] < kMaxSubdivisionLevel) {
                    next[t] = std::min(2 * next[t], kMaxSubdivisionLevel);
                    finer = true;
                }
                estimate += static_cast<std::size_t>(next[t]) * static_cast<std::size_t>(next[t]);
            }
            const std::size_t stop = requests[r].stopAtTriangles;
            if (!finer || (stop != 0 && estimate >= stop) ||
                estimate > kMaxSubdividedTriangles / 2) {
                active[r] = false; // over budget at the finest levels it may use
                continue;
            }
            result.choice.levels = std::move(next);
        }
    }
}

Refinement refineGouraud(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                         int budget, const PhongReference& reference, const DrawScene& draw) {
    return refineGouraudAll(scene, phongFrame, {{instance, 0}}, budget, reference, draw).front();
}

} // namespace shadelab::choice
