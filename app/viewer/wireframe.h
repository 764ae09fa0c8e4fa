#pragma once
// The wireframe overlay of `view` (W): each mesh's triangle edges, each edge once, drawn as
// GL_LINES with shaders/wireframe.vert/.frag after the shaded surface, using the same
// uMVMatrix and uPMatrix (instanceMatrices) as the surface so the lines sit on it. A separate
// small drawer rather than a Renderer mode: the overlay is a viewing aid, not one of the
// lecture's shading modes, and `render` never draws it.
#include <vector>

#include "gpu/gl_api.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::viewer {

class WireframeOverlay {
public:
    explicit WireframeOverlay(const gpu::GlApi& gl) : gl_(gl) {}
    ~WireframeOverlay();
    WireframeOverlay(const WireframeOverlay&) = delete;
    WireframeOverlay& operator=(const WireframeOverlay&) = delete;

    // Draws into the bound framebuffer over what is there, testing against its depth. The
    // program and the edge buffers are made on the first call and kept.
    void draw(const Scene& scene, const Frame& frame);

private:
    struct GpuEdges {
        GLuint vertexArray = 0;
        GLuint buffers[2] = {0, 0}; // positions, line indices
        GLsizei indexCount = 0;
    };
    void prepare(const Scene& scene);

    const gpu::GlApi& gl_;
    GLuint program_ = 0;
    GLint mvMatrix_ = -1, pMatrix_ = -1, wireColor_ = -1;
    std::vector<GpuEdges> meshes_; // per Scene::meshes entry
};

} // namespace shadelab::viewer
