#include "gpu/renderer.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"
#include "scene/normals.h"

namespace shadelab::gpu {
namespace {

template <typename T>
GLuint uploadArray(const GlApi& gl, GLenum target, const std::vector<T>& data) {
    GLuint buffer = 0;
    gl.GenBuffers(1, &buffer);
    gl.BindBuffer(target, buffer);
    gl.BufferData(target, static_cast<GLsizeiptr>(data.size() * sizeof(T)), data.data(),
                  GL_STATIC_DRAW);
    return buffer;
}

void setFloatAttribute(const GlApi& gl, GLuint location, int components) {
    gl.EnableVertexAttribArray(location);
    gl.VertexAttribPointer(location, components, GL_FLOAT, GL_FALSE, 0, nullptr);
}

bool isMipmapFilter(int filter) {
    return filter == GL_NEAREST_MIPMAP_NEAREST || filter == GL_LINEAR_MIPMAP_NEAREST ||
           filter == GL_NEAREST_MIPMAP_LINEAR || filter == GL_LINEAR_MIPMAP_LINEAR;
}
bool isWrap(int wrap) {
    return wrap == GL_REPEAT || wrap == GL_CLAMP_TO_EDGE || wrap == GL_MIRRORED_REPEAT;
}

mat4 toFloat(const dmat4& m) { return mat4(m); }
mat3 toFloat(const dmat3& m) { return mat3(m); }

} // namespace

Renderer::Renderer(const Context& context)
    : context_(context), gl_(context.gl()),
      programs_(std::make_shared<std::vector<std::unique_ptr<Program>>>()) {}

Renderer::Renderer(const Context& context, const Renderer& programsOf)
    : context_(context), gl_(context.gl()), programs_(programsOf.programs_) {
    if (&programsOf.context_ != &context)
        throw Error("renderers share programs only on one context");
}

Renderer::~Renderer() {
    context_.makeCurrent(); // delete the objects in their own context
    releaseScene();
    programs_.reset();
    if (framebuffer_) gl_.DeleteFramebuffers(1, &framebuffer_);
    if (colorBuffer_) gl_.DeleteRenderbuffers(1, &colorBuffer_);
    if (depthBuffer_) gl_.DeleteRenderbuffers(1, &depthBuffer_);
}

void Renderer::releaseScene() {
    for (auto& [key, mesh] : meshes_) {
        gl_.DeleteVertexArrays(1, &mesh.vertexArray);
        gl_.DeleteBuffers(static_cast<GLsizei>(mesh.buffers.size()), mesh.buffers.data());
    }
    meshes_.clear();
    for (auto& [index, texture] : textures_)
        gl_.DeleteTextures(1, &texture);
    textures_.clear();
    scene_ = nullptr;
    draws_.clear();
}

void Renderer::setScene(const Scene& scene) {
    context_.makeCurrent();
    releaseScene();
    scene_ = &scene;
    draws_ = planDraws(scene); // once per scene: the frames the bench times do not plan again
}

int Renderer::maxFramebufferSize() const {
    GLint renderbuffer = 0;
    GLint viewport[2] = {0, 0};
    gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
    gl_.GetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    return std::min({renderbuffer, viewport[0], viewport[1]});
}

VertexArrays vertexArraysFor(const Mesh& source, VertexLayout layout) {
    VertexArrays out;
    switch (layout) {
    case VertexLayout::FileNormals:
        out.mesh = withNormals(source, NormalSource::File);
        break;
    case VertexLayout::AveragedNormals:
        out.mesh = withNormals(source, NormalSource::Averaged);
        break;
    case VertexLayout::FaceNormals:
        out.mesh = withNormals(source, NormalSource::Face);
        break;
    case VertexLayout::Flat:
        out.mesh = unshareVertices(source);
        out.faces = faceAttributes(out.mesh);
        break;
    }
    // An unshared mesh's indices are 0, 1, 2, ...: drawn without an index buffer.
    out.indexed = layout == VertexLayout::FileNormals || layout == VertexLayout::AveragedNormals;
    if (layout == VertexLayout::FileNormals && source.normals.empty()) out.indexed = false;
    return out;
}

Renderer::GpuMesh& Renderer::meshFor(int meshIndex, VertexLayout layout) {
    const auto key = std::make_pair(meshIndex, layout);
    if (auto it = meshes_.find(key); it != meshes_.end()) return it->second;

    const Mesh& source = scene_->meshes[meshIndex];
    const Material& material = scene_->materialOf(source);
    // The file's own normals are uploaded from the scene itself, not from a copy (what a cut
    // mesh of --mode auto uses: the viewer uploads one whenever the choice changes).
    const bool asItIs = layout == VertexLayout::FileNormals && !source.normals.empty();
    const VertexArrays arrays =
        asItIs ? VertexArrays{{}, {}, true} : vertexArraysFor(source, layout);
    const Mesh& mesh = asItIs ? source : arrays.mesh;

    GpuMesh gpu;
    gl_.GenVertexArrays(1, &gpu.vertexArray);
    gl_.BindVertexArray(gpu.vertexArray);
    const auto attribute = [&](const auto& data, GLuint location, int components) {
        gpu.buffers.push_back(uploadArray(gl_, GL_ARRAY_BUFFER, data));
        setFloatAttribute(gl_, location, components);
    };
    attribute(mesh.positions, kPositionLocation, 3);
    if (layout == VertexLayout::Flat) {
        attribute(arrays.faces.centroids, kFaceCentroidLocation, 3);
        attribute(arrays.faces.normals, kFaceNormalLocation, 3);
    } else {
        attribute(mesh.normals, kNormalLocation, 3);
    }
    // Only the texture coordinates the material samples, only colours the mesh has.
    const auto& texcoords = mesh.texcoords[material.baseColorTexCoord];
    if (material.baseColorTexture >= 0 && !texcoords.empty())
        attribute(texcoords, kTexCoordLocation, 2);
    if (!mesh.colors.empty()) attribute(mesh.colors, kColorLocation, 4);

    gpu.indexed = arrays.indexed;
    if (gpu.indexed) {
        gpu.buffers.push_back(uploadArray(gl_, GL_ELEMENT_ARRAY_BUFFER, mesh.indices));
        gpu.vertexCount = static_cast<GLsizei>(mesh.indices.size());
    } else {
        gpu.vertexCount = static_cast<GLsizei>(mesh.positions.size());
    }
    gl_.BindVertexArray(0);
    gl_.check("uploading a mesh");
    return meshes_.emplace(key, std::move(gpu)).first->second;
}

Program& Renderer::programFor(const ShaderVariant& variant) {
    for (auto& program : *programs_)
        if (program->variant() == variant) return *program;
    programs_->push_back(std::make_unique<Program>(gl_, variant));
    return *programs_->back();
}

GLuint Renderer::textureFor(int textureIndex) {
    if (auto it = textures_.find(textureIndex); it != textures_.end()) return it->second;
    const Texture& texture = scene_->textures[textureIndex];
    const Image& image = scene_->images[texture.image];
    const Sampler& sampler = texture.sampler;
    GLuint id = 0;
    gl_.GenTextures(1, &id);
    gl_.BindTexture(GL_TEXTURE_2D, id);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Rows go up top row first, so t = 0 is the image's top row, which is where glTF puts v = 0.
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, image.width(), image.height(), 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, image.data());
    const int minFilter = (isMipmapFilter(sampler.minFilter) || sampler.minFilter == GL_NEAREST ||
                           sampler.minFilter == GL_LINEAR)
                              ? sampler.minFilter
                              : GL_LINEAR_MIPMAP_LINEAR;
    const int magFilter = sampler.magFilter == GL_NEAREST ? GL_NEAREST : GL_LINEAR;
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, minFilter);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, magFilter);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S,
                      isWrap(sampler.wrapS) ? sampler.wrapS : GL_REPEAT);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T,
                      isWrap(sampler.wrapT) ? sampler.wrapT : GL_REPEAT);
    if (isMipmapFilter(minFilter)) gl_.GenerateMipmap(GL_TEXTURE_2D);
    gl_.check("uploading a texture");
    textures_.emplace(textureIndex, id);
    return id;
}

VertexLayout vertexLayoutFor(const Frame& frame, const Draw& draw) {
    if (drawMode(frame, draw) == ShadingMode::Flat) return VertexLayout::Flat;
    if (draw.mesh->normalsAsInterpolated)
        return VertexLayout::FileNormals; // its own, whatever --normals says
    switch (frame.normals) {
    case NormalSource::File:
        return VertexLayout::FileNormals;
    case NormalSource::Averaged:
        return VertexLayout::AveragedNormals;
    case NormalSource::Face:
        return VertexLayout::FaceNormals;
    }
    return VertexLayout::FileNormals;
}

ShaderVariant shaderVariantFor(const Frame& frame, const Draw& draw) {
    ShaderVariant variant;
    variant.mode = drawMode(frame, draw);
    variant.textured = draw.textured;
    variant.vertexColors = draw.vertexColors;
    variant.lightCount = static_cast<int>(frame.lights.size());
    variant.spotLights = std::any_of(frame.lights.begin(), frame.lights.end(),
                                     [](const LightEye& l) { return l.spot; });
    variant.alphaMode = draw.material->alphaMode;
    variant.precision = frame.precision;
    variant.interpolation = frame.interpolation;
    variant.specularGuard = frame.specularGuard;
    // Only Phong's fragment stage has an interpolated normal to renormalise.
    variant.renormalizeNormal = frame.renormalizeNormal && variant.mode == ShadingMode::Phong;
    variant.ambientTerm = frame.ambientTerm;
    variant.diffuseTerm = frame.diffuseTerm;
    variant.specularTerm = frame.specularTerm;
    variant.undefinedGuards = frame.undefinedGuards;
    variant.normalsAsGiven = variant.mode != ShadingMode::Flat && draw.mesh->normalsAsInterpolated;
    return variant;
}

LightUniforms lightUniforms(const Frame& frame) {
    LightUniforms out;
    for (const LightEye& light : frame.lights) {
        out.positions.push_back(light.position);
        out.diffuse.push_back(light.diffuse);
        out.specular.push_back(light.specular);
        out.spotDirections.push_back(light.spotDirection);
        out.spotScaleOffsets.push_back(vec2(light.spotScale, light.spotOffset));
    }
    return out;
}

void Renderer::drawInstance(const Frame& frame, const Draw& draw, FrameState& state) {
    const Mesh& mesh = *draw.mesh;
    if (mesh.indices.empty()) return;
    const Material& material = *draw.material;

    // The layout, the program and the uploaded mesh follow from the mesh, the material and the
    // mode (and the frame): decided again only when one of them changes.
    const ShadingMode mode = drawMode(frame, draw);
    const bool sameKind =
        state.program && state.mesh == &mesh && state.material == &material && state.mode == mode;
    if (!sameKind) {
        const VertexLayout layout = vertexLayoutFor(frame, draw);
        state.program = &programFor(shaderVariantFor(frame, draw));
        state.gpu = &meshFor(draw.instance->mesh, layout);
    }
    Program& program = *state.program;
    const bool programChanged = state.usedProgram != program.id();
    if (programChanged) {
        gl_.UseProgram(program.id());
        state.usedProgram = program.id();
    }
    setFrameUniforms(frame, program, state);
    // The material's, when it or the program changes.
    if (!sameKind || programChanged) setMaterialUniforms(material, program);
    state.mesh = &mesh;
    state.material = &material;
    state.mode = mode;
    const InstanceMatrices matrices = setInstanceUniforms(frame, *draw.instance, program);
    setFaceCulling(material, matrices.mirrored, state);
    drawMesh(*state.gpu, state);
}

// What every draw of the frame shares: once a frame in each program (GL keeps a program's
// uniforms until they are set again).
void Renderer::setFrameUniforms(const Frame& frame, const Program& program, FrameState& state) {
    if (std::find(state.framed.begin(), state.framed.end(), program.id()) != state.framed.end())
        return;
    const ProgramUniforms& u = program.uniforms();
    const mat4 pMatrix = toFloat(frame.clipFromEye);
    gl_.UniformMatrix4fv(u.pMatrix, 1, GL_FALSE, glm::value_ptr(pMatrix));
    const LightUniforms& lights = state.lights;
    const auto count = static_cast<GLsizei>(frame.lights.size());
    gl_.Uniform3fv(u.ambientLightColor, 1, glm::value_ptr(frame.ambient));
    gl_.Uniform4fv(u.lightPosition, count, glm::value_ptr(lights.positions[0]));
    gl_.Uniform3fv(u.diffuseLightColor, count, glm::value_ptr(lights.diffuse[0]));
    gl_.Uniform3fv(u.specularLightColor, count, glm::value_ptr(lights.specular[0]));
    if (program.variant().spotLights) {
        gl_.Uniform3fv(u.spotDirection, count, glm::value_ptr(lights.spotDirections[0]));
        gl_.Uniform2fv(u.spotScaleOffset, count, glm::value_ptr(lights.spotScaleOffsets[0]));
    }
    gl_.Uniform1f(u.shininess, frame.shininess);
    state.framed.push_back(program.id());
}

void Renderer::setMaterialUniforms(const Material& material, const Program& program) {
    const ProgramUniforms& u = program.uniforms();
    gl_.Uniform4fv(u.baseColorFactor, 1, glm::value_ptr(material.baseColorFactor));
    if (material.alphaMode == AlphaMode::Mask) gl_.Uniform1f(u.alphaCutoff, material.alphaCutoff);
    if (program.variant().textured) {
        gl_.ActiveTexture(GL_TEXTURE0);
        gl_.BindTexture(GL_TEXTURE_2D, textureFor(material.baseColorTexture));
        gl_.Uniform1i(u.sampler, 0);
    }
}

// The instance's own: its model-view and normal matrices.
InstanceMatrices Renderer::setInstanceUniforms(const Frame& frame, const Instance& instance,
                                               const Program& program) {
    const ProgramUniforms& u = program.uniforms();
    const InstanceMatrices matrices = instanceMatrices(frame, instance);
    const mat4 mvMatrix = toFloat(matrices.eyeFromModel);
    const mat3 nMatrix = toFloat(matrices.normalEyeFromModel);
    gl_.UniformMatrix4fv(u.mvMatrix, 1, GL_FALSE, glm::value_ptr(mvMatrix));
    gl_.UniformMatrix3fv(u.nMatrix, 1, GL_FALSE, glm::value_ptr(nMatrix));
    return matrices;
}

// GL decides front and back from the winding in window space; a mirroring transform turns
// counter-clockwise triangles clockwise there.
void Renderer::setFaceCulling(const Material& material, bool mirrored, FrameState& state) {
    if (const int culling = material.doubleSided ? 0 : 1; culling != state.culling) {
        if (culling == 0) {
            gl_.Disable(GL_CULL_FACE);
        } else {
            gl_.Enable(GL_CULL_FACE);
            gl_.CullFace(GL_BACK);
        }
        state.culling = culling;
    }
    if (const GLenum frontFace = mirrored ? GL_CW : GL_CCW; frontFace != state.frontFace) {
        gl_.FrontFace(frontFace);
        state.frontFace = frontFace;
    }
}

void Renderer::drawMesh(const GpuMesh& gpu, FrameState& state) {
    if (gpu.vertexArray != state.boundVertexArray) {
        gl_.BindVertexArray(gpu.vertexArray);
        state.boundVertexArray = gpu.vertexArray;
    }
    if (gpu.indexed)
        gl_.DrawElements(GL_TRIANGLES, gpu.vertexCount, GL_UNSIGNED_INT, nullptr);
    else
        gl_.DrawArrays(GL_TRIANGLES, 0, gpu.vertexCount);
}

void Renderer::draw(const Frame& frame) {
    if (!scene_) throw Error("internal: Renderer::draw without a scene");
    gl_.Viewport(0, 0, frame.width, frame.height);
    gl_.ClearColor(frame.background.r, frame.background.g, frame.background.b, frame.background.a);
    gl_.ClearDepthf(1.0f);
    gl_.DepthMask(GL_TRUE);
    gl_.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    drawInViewport(frame);
}

void Renderer::drawAt(const Frame& frame, int x, int y) {
    if (!scene_) throw Error("internal: Renderer::drawAt without a scene");
    gl_.Viewport(x, y, frame.width, frame.height);
    // The scissor keeps a wireframe's line ends to the pane; the caller cleared it.
    gl_.Scissor(x, y, frame.width, frame.height);
    gl_.Enable(GL_SCISSOR_TEST);
    drawInViewport(frame);
    gl_.Disable(GL_SCISSOR_TEST);
}

void Renderer::drawInViewport(const Frame& frame) {
    gl_.Enable(GL_DEPTH_TEST);
    gl_.DepthFunc(GL_LESS);
    gl_.Disable(GL_BLEND);
    // shading/draw_plan.h's order, which the reference follows too: blended surfaces after the
    // opaque ones, testing depth but not writing it.
    bool blending = false;
    FrameState state;
    state.lights = lightUniforms(frame);
    for (const Draw& draw : draws_) {
        if (draw.blended && !blending) {
            gl_.Enable(GL_BLEND);
            gl_.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE,
                                  GL_ONE_MINUS_SRC_ALPHA);
            gl_.DepthMask(GL_FALSE);
            blending = true;
        }
        drawInstance(frame, draw, state);
    }
    gl_.BindVertexArray(0);
    gl_.DepthMask(GL_TRUE);
    gl_.Disable(GL_BLEND);
    gl_.check("drawing the scene");
}

void Renderer::ensureFramebuffer(int width, int height, bool floatDepth) {
    const int limit = maxFramebufferSize();
    if (width > limit || height > limit)
        throw Error("--size {}x{}: larger than this driver's limit of {} pixels a side", width,
                    height, limit);
    if (framebuffer_ && width == framebufferWidth_ && height == framebufferHeight_ &&
        floatDepth == framebufferFloatDepth_)
        return;
    if (!framebuffer_) {
        gl_.GenFramebuffers(1, &framebuffer_);
        gl_.GenRenderbuffers(1, &colorBuffer_);
        gl_.GenRenderbuffers(1, &depthBuffer_);
    }
    gl_.BindRenderbuffer(GL_RENDERBUFFER, colorBuffer_);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
    gl_.BindRenderbuffer(GL_RENDERBUFFER, depthBuffer_);
    gl_.RenderbufferStorage(
        GL_RENDERBUFFER, floatDepth ? GL_DEPTH_COMPONENT32F : GL_DEPTH_COMPONENT24, width, height);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                colorBuffer_);
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depthBuffer_);
    gl_.check("creating the off-screen framebuffer");
    const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE)
        throw Error("--size {}x{}: the off-screen framebuffer is incomplete (0x{:04x})", width,
                    height, status);
    framebufferWidth_ = width;
    framebufferHeight_ = height;
    framebufferFloatDepth_ = floatDepth;
}

Image readFramebuffer(const GlApi& gl, int width, int height, const char* what) {
    return readFramebuffer(gl, 0, 0, width, height, what);
}

Image readFramebuffer(const GlApi& gl, int x, int y, int width, int height, const char* what) {
    Image image(width, height);
    std::vector<std::uint8_t> bottomUp(image.byteCount());
    gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
    gl.ReadPixels(x, y, width, height, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
    gl.check(what);
    // GL's row 0 is the bottom of the picture; an Image's row 0 is the top.
    const std::size_t rowBytes = static_cast<std::size_t>(width) * 4;
    for (int row = 0; row < height; ++row)
        std::memcpy(image.data() + static_cast<std::size_t>(row) * rowBytes,
                    bottomUp.data() + static_cast<std::size_t>(height - 1 - row) * rowBytes,
                    rowBytes);
    return image;
}

Image Renderer::render(const Frame& frame) {
    context_.makeCurrent();
    drawOffscreen(frame, false);
    return readOffscreen(frame);
}

void Renderer::drawOffscreen(const Frame& frame, bool finish) {
    ensureFramebuffer(frame.width, frame.height, frame.floatDepth);
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    draw(frame);
    if (finish) gl_.Finish();
}

Image Renderer::readOffscreen(const Frame& frame) {
    gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    return readFramebuffer(gl_, frame.width, frame.height, "reading back the image");
}

} // namespace shadelab::gpu
