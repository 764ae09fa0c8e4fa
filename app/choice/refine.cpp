#include "choice/refine.h"

#include <algorithm>

#include "compare/image_compare.h"
#include "core/error.h"
#include "scene/subdivision.h"

namespace shadelab::choice {

PhongReference phongReference(const Scene& scene, const Frame& phongFrame, const DrawScene& draw) {
    PhongReference reference;
    reference.image = draw(scene, phongFrame);
    ref::RefOptions options;
    options.sources = &reference.sources;
    ref::renderReference(scene, phongFrame, options); // only its sources are used
    return reference;
}

Measurement measure(const Scene& scene, const Frame& phongFrame, std::size_t instance,
                    const DrawingChoice& candidate, const PhongReference& reference, const DrawScene& draw) {
    std::vector<DrawingChoice> choices(scene.instances.size(), DrawingChoice{});
    choices.at(instance) = candidate;
    Frame frame = phongFrame;
    const Scene chosen = withChoices(scene, frame, choices);
    const Image image = draw(chosen, frame);
    const Image& phong = reference.image;
    if (image.width() != phong.width() || image.height() != phong.height())
        throw Error("measuring a candidate: its image is {}x{}, the reference {}x{}", image.width(),
                    image.height(), phong.width(), phong.height());
    const Mesh& mesh = scene.meshes[scene.instances[instance].mesh];
    Measurement m;
    m.triangles = chosen.meshes[chosen.instances[instance].mesh].triangleCount();
    m.largestPerTriangle.assign(mesh.triangleCount(), 0);
    const Rgba8 background = phong.at(0, 0);
    for (int y = 0; y < phong.height(); ++y)
        for (int x = 0; x < phong.width(); ++x) {
            const ref::PixelSource& source = reference.sources[static_cast<std::size_t>(y) * phong.width() + x];
            if (source.instance != instance) continue;
            ++m.pixels;
            if (image.at(x, y) == background) { // drawn in the reference only
                ++m.coveredInOneOnly;
                continue;
            }
            const int d = channelDifference(image.at(x, y), phong.at(x, y));
            m.largest = std::max(m.largest, d);
            int& worst = m.largestPerTriangle[source.triangle];
            worst = std::max(worst, d);
        }
    return m;
}

Refinement refineGouraud(const Scene& scene, const Frame& phongFrame, std::size_t instance, int budget,
                         const PhongReference& reference, const DrawScene& draw) {
    const Mesh& mesh = scene.meshes.at(scene.instances.at(instance).mesh);
    Refinement r;
    r.choice = {ShadingMode::Gouraud, std::vector<int>(mesh.triangleCount(), 1)};
    for (;;) {
        ++r.rounds;
        r.measurement = measure(scene, phongFrame, instance, r.choice, reference, draw);
        if (r.measurement.largest <= budget) {
            r.withinBudget = true;
            return r;
        }
        bool finer = false;
        for (std::size_t t = 0; t < mesh.triangleCount(); ++t)
            if (r.measurement.largestPerTriangle[t] > budget && r.choice.levels[t] < kMaxSubdivisionLevel) {
                r.choice.levels[t] = std::min(2 * r.choice.levels[t], kMaxSubdivisionLevel);
                finer = true;
            }
        if (!finer) return r; // over budget at the finest levels it may use
    }
}

} // namespace shadelab::choice
