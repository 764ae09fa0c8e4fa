#include "shading/drawing_choice.h"

#include <cstdint>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "scene/normals.h"
#include "scene/subdivision.h"

namespace shadelab {

bool DrawingChoice::subdivides() const {
    if (mode != ShadingMode::Gouraud) return false;
    for (int level : levels)
        if (level > 1) return true;
    return false;
}

bool DrawingChoice::mixed() const { return mode == ShadingMode::Gouraud && phongCount() > 0; }

std::size_t DrawingChoice::phongCount() const {
    std::size_t count = 0;
    for (char p : phong)
        count += p != 0;
    return count;
}

std::vector<double> windowAreas2(const Mesh& mesh, const Instance& instance, const Frame& frame) {
    const InstanceMatrices m = instanceMatrices(frame, instance);
    const dmat4 clipFromModel = frame.clipFromEye * m.eyeFromModel;
    std::vector<double> areas(mesh.triangleCount(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        dvec2 s[3];
        bool inFront = true;
        for (int i = 0; i < 3 && inFront; ++i) {
            const dvec4 clip =
                clipFromModel * dvec4(dvec3(mesh.positions[mesh.indices[3 * t + i]]), 1.0);
            inFront = clip.w > 0.0;
            s[i] = dvec2((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                         (clip.y / clip.w + 1.0) * 0.5 * frame.height);
        }
        if (!inFront) continue;
        const double twice =
            (s[1].x - s[0].x) * (s[2].y - s[0].y) - (s[2].x - s[0].x) * (s[1].y - s[0].y);
        areas[t] = m.mirrored ? -twice : twice;
    }
    return areas;
}

std::vector<char> windowFacing(const Mesh& mesh, const Instance& instance, const Frame& frame) {
    const std::vector<double> areas = windowAreas2(mesh, instance, frame);
    std::vector<char> facing(areas.size(), 2);
    for (std::size_t t = 0; t < areas.size(); ++t)
        if (areas[t] > 0.0)
            facing[t] = 1;
        else if (areas[t] < 0.0)
            facing[t] = 0;
    return facing;
}

ChosenMeshes chosenMeshes(const Scene& scene, const Instance& instance, const Frame& frame,
                          const DrawingChoice& choice) {
    ChosenMeshes out;
    if (choice.simplifies()) {
        out.drawn = *choice.simplified;
        return out;
    }
    // The normals Gouraud and Phong would use (--normals), then Phong's at every new vertex.
    const Mesh source = withNormals(scene.meshes[instance.mesh], frame.normals);
    if (!choice.phong.empty() && choice.phong.size() != source.triangleCount())
        throw Error("a mixed drawing of {} triangles for a mesh of {}", choice.phong.size(),
                    source.triangleCount());
    const std::vector<int> levels =
        choice.levels.empty() ? std::vector<int>(source.triangleCount(), 1) : choice.levels;
    const dmat3 normalMatrix = instanceMatrices(frame, instance).normalEyeFromModel;
    Subdivided cut = subdivide(source, levels, normalMatrix, samplesTexture(scene, source),
                               choice.contoursWhole ? windowFacing(source, instance, frame)
                                                    : std::vector<char>{});
    if (choice.mixed()) {
        // The same vertices, the triangles parted by their parent's mode.
        std::vector<std::uint32_t> phongIndices, gouraudIndices;
        for (std::size_t t = 0; t < cut.parentTriangle.size(); ++t) {
            std::vector<std::uint32_t>& into =
                choice.phong[cut.parentTriangle[t]] ? phongIndices : gouraudIndices;
            into.insert(into.end(), cut.mesh.indices.begin() + 3 * t,
                        cut.mesh.indices.begin() + 3 * t + 3);
        }
        out.phongPart = withOnlyUsedVertices(cut.mesh, phongIndices);
        out.drawn = withOnlyUsedVertices(cut.mesh, gouraudIndices);
    } else {
        out.drawn = std::move(cut.mesh);
    }
    return out;
}

Scene withChoices(Scene scene, Frame& frame, std::span<const DrawingChoice> choices) {
    if (choices.size() != scene.instances.size())
        throw Error("{} drawing choices for {} instances", choices.size(), scene.instances.size());
    frame.instanceModes.clear();
    std::vector<Instance> phongParts;
    for (std::size_t i = 0; i < choices.size(); ++i) {
        const DrawingChoice& choice = choices[i];
        frame.instanceModes.push_back(choice.mode);
        if (choice.asGiven()) continue;
        Instance& instance = scene.instances[i];
        ChosenMeshes meshes = chosenMeshes(scene, instance, frame, choice);
        if (meshes.phongPart) {
            scene.meshes.push_back(std::move(*meshes.phongPart));
            Instance part = instance;
            part.mesh = static_cast<int>(scene.meshes.size() - 1);
            phongParts.push_back(part);
        }
        scene.meshes.push_back(std::move(meshes.drawn));
        instance.mesh = static_cast<int>(scene.meshes.size() - 1);
    }
    for (const Instance& part : phongParts) {
        scene.instances.push_back(part);
        frame.instanceModes.push_back(ShadingMode::Phong);
    }
    return scene;
}

} // namespace shadelab
