#include "choice/window_coverage.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "choice/draw_work.h"
#include "shading/drawing_choice.h"

namespace shadelab::choice {

namespace {
// Each triangle's front-facing window area in pixels (both faces when double-sided; nothing
// where it crosses the eye plane).
std::vector<double> windowAreas(const Scene& scene, const Mesh& mesh, const Instance& instance,
                                const Frame& frame) {
    const bool doubleSided = mesh.material >= 0 &&
                             static_cast<std::size_t>(mesh.material) < scene.materials.size() &&
                             scene.materials[mesh.material].doubleSided;
    std::vector<double> areas = windowAreas2(mesh, instance, frame);
    for (double& a : areas)
        a = a > 0.0 || (doubleSided && a < 0.0) ? 0.5 * std::abs(a) : 0.0; // NaN: 0
    return areas;
}

std::size_t pixelsOf(const std::vector<double>& areas, const Frame& frame) {
    double area = 0.0;
    for (double a : areas)
        area += a;
    const double image = static_cast<double>(frame.width) * frame.height;
    return static_cast<std::size_t>(std::min(area, image));
}
} // namespace

std::size_t predictedPixels(const Scene& scene, const Mesh& mesh, const Instance& instance,
                            const Frame& frame) {
    return pixelsOf(windowAreas(scene, mesh, instance, frame), frame);
}

ModelBox modelBox(const Mesh& mesh) {
    ModelBox box;
    if (mesh.positions.empty()) return box;
    box.empty = false;
    box.low = box.high = dvec3(mesh.positions[0]);
    box.vertexRuns = vertexShaderRuns(mesh.indices);
    for (const vec3& p : mesh.positions) {
        box.low = glm::min(box.low, dvec3(p));
        box.high = glm::max(box.high, dvec3(p));
    }
    return box;
}

std::size_t boxPixels(const ModelBox& box, const Instance& instance, const Frame& frame) {
    const std::size_t image =
        static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
    if (box.empty) return 0;
    const dvec3 low = box.low, high = box.high;
    const dmat4 clipFromModel = frame.clipFromEye * instanceMatrices(frame, instance).eyeFromModel;
    constexpr double kFar = std::numeric_limits<double>::infinity();
    dvec2 lo(kFar), hi(-kFar);
    for (int corner = 0; corner < 8; ++corner) {
        const dvec3 p((corner & 1) ? high.x : low.x, (corner & 2) ? high.y : low.y,
                      (corner & 4) ? high.z : low.z);
        const dvec4 clip = clipFromModel * dvec4(p, 1.0);
        if (!(clip.w > 0.0)) return image;
        const dvec2 s((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                      (clip.y / clip.w + 1.0) * 0.5 * frame.height);
        lo = glm::min(lo, s);
        hi = glm::max(hi, s);
    }
    const double w = std::clamp(std::ceil(hi.x) + 1.0, 0.0, double(frame.width)) -
                     std::clamp(std::floor(lo.x) - 1.0, 0.0, double(frame.width));
    const double h = std::clamp(std::ceil(hi.y) + 1.0, 0.0, double(frame.height)) -
                     std::clamp(std::floor(lo.y) - 1.0, 0.0, double(frame.height));
    return static_cast<std::size_t>(std::max(0.0, w) * std::max(0.0, h));
}

} // namespace shadelab::choice
