#pragma once
// The GPU-style pipeline: draws a Scene as a Frame describes it with the shaders of shaders/,
// on whatever GL ES 3 context it is given. The same code draws for `render` (headless, into
// an FBO, read back) and for the viewer's window (into its default framebuffer).
//
// It uploads and compiles only what a draw needs, on first use, and keeps it: per mesh the
// vertex layout of the mode (indexed with vertex normals for Gouraud and Phong, one vertex per
// triangle corner with face centroid and normal for flat), per material the textures it
// samples, per ShaderVariant one program.
#include <map>
#include <memory>
#include <vector>

#include "core/image.h"
#include "gpu/platform/context.h"
#include "gpu/program.h"
#include "gpu/shader_variant.h"
#include "scene/normals.h"
#include "scene/scene.h"
#include "shading/draw_plan.h"
#include "shading/frame.h"

namespace shadelab::gpu {

// Reads the bound framebuffer's colour (0, 0, width, height) as an Image, flipping GL's
// bottom-up rows so row 0 is the top. `what` names it in a GL error.
Image readFramebuffer(const GlApi& gl, int width, int height, const char* what);
// The rectangle whose lower-left pixel is (x, y) (GL's window coordinates): one pane's.
Image readFramebuffer(const GlApi& gl, int x, int y, int width, int height, const char* what);

// The frame's lights as the shaders' uniform arrays (uLightPosition[NUM_LIGHTS], ...), one
// entry per light in the frame's order.
struct LightUniforms {
    std::vector<vec4> positions;
    std::vector<vec3> diffuse, specular, spotDirections;
    std::vector<vec2> spotScaleOffsets;
};
LightUniforms lightUniforms(const Frame& frame);

// What a draw sends GL, decided apart from the Renderer so that another program can send the
// same (app/measure/bare/ draws the built-in scene with these and nothing else of shadelab's).
// The vertex layout of a mode: indexed with vertex normals (from the file, averaged, or per
// face) for Gouraud and Phong, one vertex per triangle corner with face centroid and normal
// for flat.
enum class VertexLayout { FileNormals, AveragedNormals, FaceNormals, Flat };
VertexLayout vertexLayoutFor(const Frame& frame, const Draw& draw);
ShaderVariant shaderVariantFor(const Frame& frame, const Draw& draw);
// The arrays a layout uploads: the mesh (with the layout's normals, unshared for flat), the
// flat layout's face attributes, and whether it is drawn through an index buffer.
struct VertexArrays {
    Mesh mesh;
    FaceAttributes faces;
    bool indexed = false;
};
VertexArrays vertexArraysFor(const Mesh& source, VertexLayout layout);

class Renderer {
public:
    explicit Renderer(const Context& context);
    // A renderer on the same context that shares `programsOf`'s compiled programs (both add
    // to one cache), so a second scene in the same window never waits for the compiler
    // (the viewer's untextured and auto scenes).
    Renderer(const Context& context, const Renderer& programsOf);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    // The scene must outlive its use; setting another drops what was uploaded for the last.
    void setScene(const Scene& scene);

    // render(), setScene() and the destructor make the renderer's context current first (a
    // process may hold an EGL and an OSMesa context); draw(), drawOffscreen() and
    // readOffscreen() leave that to the caller, so a timed frame times only the frame.
    //
    // Draws into the currently bound framebuffer (viewport 0, 0, width, height): clears to the
    // background, then the opaque and masked instances, then the blended ones in scene order.
    void draw(const Frame& frame);
    // The same into the rectangle of the frame's size whose lower-left corner is (x, y) (GL's
    // window coordinates, y up), which the caller has cleared to the background (the viewer
    // clears its window once for all its panes: a scissored clear per pane cost llvmpipe more
    // than the pane's drawing). Its pixels are draw()'s: a viewport offset by whole pixels moves
    // every sample with it.
    void drawAt(const Frame& frame, int x, int y);

    // Draws into an off-screen RGBA8 + 24-bit depth framebuffer (32-bit float depth with
    // frame.floatDepth) of the frame's size and reads it back, rows top to bottom.
    Image render(const Frame& frame);

    // render() in its two halves, for timing them apart (shadelab bench): drawOffscreen()
    // draws into the off-screen framebuffer and, with `finish`, waits for the driver to
    // complete (glFinish); readOffscreen() reads the last drawOffscreen() image back.
    void drawOffscreen(const Frame& frame, bool finish);
    Image readOffscreen(const Frame& frame);

    // Largest width or height render() accepts (GL_MAX_RENDERBUFFER_SIZE, GL_MAX_VIEWPORT_DIMS).
    int maxFramebufferSize() const;
    int programsCompiled() const { return static_cast<int>(programs_->size()); }

private:
    struct GpuMesh {
        GLuint vertexArray = 0;
        std::vector<GLuint> buffers;
        GLsizei vertexCount = 0; // draw count: indices, or vertices when not indexed
        bool indexed = false;
    };

    // What the draws of one frame have set so far, so that the instances of one mesh in one
    // material and mode pay only for their own matrices (a million instances of a quad are a
    // million draws): GL keeps a program's uniforms, and the state, from draw to draw.
    struct FrameState {
        LightUniforms lights;       // lightUniforms(frame), once a frame
        std::vector<GLuint> framed; // programs whose per-frame uniforms are set this frame
        const Mesh* mesh = nullptr; // the last draw's mesh, material and mode ...
        const Material* material = nullptr;
        ShadingMode mode = ShadingMode::Phong;
        Program* program = nullptr; // ... and what they decided
        const GpuMesh* gpu = nullptr;
        GLuint usedProgram = 0, boundVertexArray = 0;
        int culling = -1; // 0 off, 1 back faces; -1 not set yet
        GLenum frontFace = 0;
    };

    GpuMesh& meshFor(int meshIndex, VertexLayout layout);
    Program& programFor(const ShaderVariant& variant);
    GLuint textureFor(int textureIndex);
    void drawInstance(const Frame& frame, const Draw& draw, FrameState& state);
    // drawInstance's steps, in its order.
    void setFrameUniforms(const Frame& frame, const Program& program, FrameState& state);
    void setMaterialUniforms(const Material& material, const Program& program);
    InstanceMatrices setInstanceUniforms(const Frame& frame, const Instance& instance,
                                         const Program& program);
    void setFaceCulling(const Material& material, bool mirrored, FrameState& state);
    void drawMesh(const GpuMesh& gpu, FrameState& state);
    void drawInViewport(const Frame& frame); // draw()'s work once the viewport is set
    void releaseScene();
    void ensureFramebuffer(int width, int height, bool floatDepth);

    const Context& context_;
    const GlApi& gl_;
    const Scene* scene_ = nullptr;
    std::vector<Draw> draws_; // planDraws(*scene_)
    std::map<std::pair<int, VertexLayout>, GpuMesh> meshes_;
    // Shared with the renderers made from this one; the last to go deletes them.
    std::shared_ptr<std::vector<std::unique_ptr<Program>>> programs_;
    std::map<int, GLuint> textures_;
    GLuint framebuffer_ = 0, colorBuffer_ = 0, depthBuffer_ = 0;
    int framebufferWidth_ = 0, framebufferHeight_ = 0;
    bool framebufferFloatDepth_ = false;
};

} // namespace shadelab::gpu
