#include "exact/exact_renderer.h"

#include "core/error.h"

namespace shadelab::exact {

// Placeholder until the ray caster lands: refuses every scene.
void requireAnalyticSurfaces(const Scene& scene) {
    for (const Mesh& mesh : scene.meshes)
        if (!mesh.surface)
            throw Error("--backend exact: mesh '{}' has no analytic surface; exact renders "
                        "--procedural scenes (sphere, torus, plane, teapot)",
                        mesh.name);
    throw Error("--backend exact: not built yet");
}

ExactResult renderExactDetailed(const Scene& scene, const Frame&, const ExactOptions&) {
    requireAnalyticSurfaces(scene);
    return {};
}

Image renderExact(const Scene& scene, const Frame& frame, const ExactOptions& options) {
    return renderExactDetailed(scene, frame, options).color;
}

} // namespace shadelab::exact
