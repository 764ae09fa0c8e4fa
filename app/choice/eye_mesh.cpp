#include "choice/eye_mesh.h"

#include "core/in_halves.h"
#include "shading/drawing_choice.h"

namespace shadelab::choice {

EyeMesh eyeMesh(const Mesh& mesh, const Instance& instance, const Frame& frame, int threads) {
    EyeMesh eye;
    const InstanceMatrices mats = instanceMatrices(frame, instance);
    eye.mirrored = mats.mirrored;
    const std::size_t n = mesh.positions.size();
    eye.positionEye.resize(n);
    eye.normalEye.resize(n);
    // Each vertex in eye space and in the window (w <= 0: behind the eye), once.
    std::vector<vec2> window(n);
    std::vector<char> inFront(n);
    inHalves(n, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t v = begin; v < end; ++v) {
            const dvec3 positionEye(mats.eyeFromModel * dvec4(dvec3(mesh.positions[v]), 1.0));
            eye.positionEye[v] = vec3(positionEye);
            const dvec3 normal = mats.normalEyeFromModel * dvec3(mesh.normals[v]);
            eye.normalEye[v] = vec3(glm::length(normal) > 0.0 ? glm::normalize(normal) : normal);
            const dvec4 clip = frame.clipFromEye * dvec4(positionEye, 1.0);
            inFront[v] = clip.w > 0.0;
            window[v] = vec2(dvec2((clip.x / clip.w + 1.0) * 0.5 * frame.width,
                                   (clip.y / clip.w + 1.0) * 0.5 * frame.height));
        }
    });
    eye.facing.assign(mesh.triangleCount(), 2);
    inHalves(eye.facing.size(), threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
            const std::uint32_t* v = &mesh.indices[3 * t];
            if (!inFront[v[0]] || !inFront[v[1]] || !inFront[v[2]]) continue;
            const dvec2 a(window[v[0]]), b(window[v[1]]), c(window[v[2]]);
            double twice = (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
            if (eye.mirrored) twice = -twice;
            eye.facing[t] = twice > 0.0 ? 1 : twice < 0.0 ? 0 : 2;
        }
    });
    return eye;
}

} // namespace shadelab::choice
