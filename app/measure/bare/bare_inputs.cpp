// shadelab-bare-inputs OUTDIR WIDTH HEIGHT: writes into OUTDIR what `shadelab render -o x.png
// --size WIDTHxHEIGHT` (the built-in sphere, Phong, the default camera and light, egl) sends to
// GL, so that shadelab-bare (bare_render.cpp) can send the same with nothing of shadelab linked
// in. measure_startup.sh times the two against each other and checks their images are equal.
//
// The values come from shadelab's own code: builtinScene, RenderSettings' defaults, resolveFrame,
// planDraws, instanceMatrices, and gpu::Renderer's public rules (vertexLayoutFor,
// shaderVariantFor, vertexArraysFor, lightUniforms), assembleStage. What the Renderer does in
// GL calls (the uniforms' order, the GL state of draw()) is written out here from
// gpu/renderer.cpp; measure_startup.sh's byte comparison of the two PNGs proves it right.
//
// OUTDIR/frame.txt holds one `NAME TYPE VALUES...` line each ('#' starts a comment):
//   NAME int|float|enum V...            the GL state of a draw (enums in hex)
//   NAME file FILE                      vertex_shader, fragment_shader, index_buffer (uint32)
//   NAME location L                     glBindAttribLocation(program, L, NAME)
//   NAME attribute L N FILE             float32 x N per vertex from FILE at location L
//   NAME uniform float|vec2|vec3|vec4|mat3|mat4 COUNT V...  glUniform*(location of NAME, COUNT, V)
// The other files are raw bytes, exactly what glShaderSource and glBufferData receive.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "gpu/gl_api.h"   // GL's enums
#include "gpu/renderer.h" // lightUniforms
#include "gpu/shader_variant.h"
#include "scene/builtin_scene.h"
#include "scene/normals.h"
#include "shading/draw_plan.h"
#include "shading/frame.h"

namespace shadelab {
namespace {

namespace fs = std::filesystem;

int parseSide(const char* text, const char* what) {
    const std::string_view s(text);
    int value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || value <= 0)
        throw Error("{} '{}': expected a positive integer", what, text);
    return value;
}

template <typename T> std::string_view bytesOf(const std::vector<T>& data) {
    return {reinterpret_cast<const char*>(data.data()), data.size() * sizeof(T)};
}

// Floats in their shortest round-trip form: strtof reads back the very same value.
std::string floats(const float* values, std::size_t count) {
    std::string out;
    for (std::size_t i = 0; i < count; ++i)
        out += fmt::format(" {}", values[i]);
    return out;
}

class Inputs {
public:
    explicit Inputs(fs::path dir) : dir_(std::move(dir)) {}
    void file(const std::string& name, std::string_view bytes) {
        writeFileAtomically(dir_ / name, bytes);
    }
    void line(const std::string& text) { text_ += text + '\n'; }
    void uniform(const char* name, const char* type, int count, const float* values,
                 std::size_t n) {
        line(fmt::format("{} uniform {} {}{}", name, type, count, floats(values, n)));
    }
    void finish() { file("frame.txt", text_); }

private:
    fs::path dir_;
    std::string text_;
};

std::string hex(unsigned value) { return fmt::format("0x{:04x}", value); }

// `shadelab render -o x.png`: no MODEL, so the built-in scene, with the options' defaults,
// which are RenderSettings' own (cli/render_options.h).
Frame builtinFrame(const Scene& scene, int width, int height) {
    RenderSettings settings;
    settings.width = width;
    settings.height = height;
    return resolveFrame(scene, settings);
}

Draw onlyDraw(const Scene& scene) {
    const std::vector<Draw> draws = planDraws(scene);
    if (draws.size() != 1 || draws[0].blended || draws[0].textured)
        throw Error("the built-in scene is no longer one opaque, untextured draw: shadelab-bare "
                    "cannot draw it (extend app/measure/bare)");
    return draws[0];
}

// Renderer::ensureFramebuffer and Renderer::draw.
void writeFramebufferState(Inputs& out, const Frame& frame) {
    out.line(fmt::format("size int {} {}", frame.width, frame.height));
    out.line("depth_format enum " +
             hex(frame.floatDepth ? GL_DEPTH_COMPONENT32F : GL_DEPTH_COMPONENT24));
    out.line(fmt::format("viewport int 0 0 {} {}", frame.width, frame.height));
    out.line("clear_color float" + floats(glm::value_ptr(frame.background), 4));
    out.line("clear_depth float 1");
    out.line("depth_mask int 1");
    out.line("depth_test int 1");
    out.line("depth_func enum " + hex(GL_LESS));
    out.line("blend int 0");
}

// The ShaderVariant's two stages and the attributes' locations.
void writeProgram(Inputs& out, const gpu::ShaderVariant& variant) {
    out.file("vertex.glsl", gpu::assembleStage(gpu::vertexFileOf(variant.mode), variant).text);
    out.file("fragment.glsl", gpu::assembleStage(gpu::fragmentFileOf(variant.mode), variant).text);
    out.line("vertex_shader file vertex.glsl");
    out.line("fragment_shader file fragment.glsl");
    // gpu::buildProgram binds every name, declared or not (gpu/program.cpp).
    const std::pair<const char*, unsigned> locations[] = {
        {"aVertexPosition", gpu::kPositionLocation},     {"aVertexNormal", gpu::kNormalLocation},
        {"aTextureCoordinates", gpu::kTexCoordLocation}, {"aVertexColor", gpu::kColorLocation},
        {"aFaceCentroid", gpu::kFaceCentroidLocation},   {"aFaceNormal", gpu::kFaceNormalLocation}};
    for (const auto& [name, location] : locations)
        out.line(fmt::format("{} location {}", name, location));
}

void writeMatrixUniforms(Inputs& out, const Frame& frame, const InstanceMatrices& matrices) {
    const mat4 mvMatrix(matrices.eyeFromModel);
    const mat4 pMatrix(frame.clipFromEye);
    const mat3 nMatrix(matrices.normalEyeFromModel);
    out.uniform("uMVMatrix", "mat4", 1, glm::value_ptr(mvMatrix), 16);
    out.uniform("uPMatrix", "mat4", 1, glm::value_ptr(pMatrix), 16);
    out.uniform("uNMatrix", "mat3", 1, glm::value_ptr(nMatrix), 9);
}

void writeLightUniforms(Inputs& out, const Frame& frame, const gpu::ShaderVariant& variant) {
    const std::size_t n = frame.lights.size();
    if (n == 0) throw Error("internal: a frame without lights");
    const gpu::LightUniforms lights = gpu::lightUniforms(frame);
    const int count = static_cast<int>(n);
    out.uniform("uAmbientLightColor", "vec3", 1, glm::value_ptr(frame.ambient), 3);
    out.uniform("uLightPosition", "vec4", count, glm::value_ptr(lights.positions[0]), 4 * n);
    out.uniform("uDiffuseLightColor", "vec3", count, glm::value_ptr(lights.diffuse[0]), 3 * n);
    out.uniform("uSpecularLightColor", "vec3", count, glm::value_ptr(lights.specular[0]), 3 * n);
    if (variant.spotLights) {
        out.uniform("uSpotDirection", "vec3", count, glm::value_ptr(lights.spotDirections[0]),
                    3 * n);
        out.uniform("uSpotScaleOffset", "vec2", count, glm::value_ptr(lights.spotScaleOffsets[0]),
                    2 * n);
    }
}

void writeMaterialUniforms(Inputs& out, const Frame& frame, const Material& material) {
    out.uniform("uShininess", "float", 1, &frame.shininess, 1);
    out.uniform("uBaseColorFactor", "vec4", 1, glm::value_ptr(material.baseColorFactor), 4);
    if (material.alphaMode == AlphaMode::Mask)
        out.uniform("uAlphaCutoff", "float", 1, &material.alphaCutoff, 1);
}

void writeFaceCulling(Inputs& out, const Material& material, bool mirrored) {
    out.line(fmt::format("cull_face int {}", material.doubleSided ? 0 : 1));
    out.line("cull_face_mode enum " + hex(GL_BACK));
    out.line("front_face enum " + hex(mirrored ? GL_CW : GL_CCW));
}

// Renderer::meshFor: one tightly packed float buffer per attribute, then the indices.
void writeVertexArrays(Inputs& out, const Draw& draw, gpu::VertexLayout layout) {
    const gpu::VertexArrays arrays = gpu::vertexArraysFor(*draw.mesh, layout);
    const Mesh& mesh = arrays.mesh;
    const auto attribute = [&](const char* name, const auto& data, unsigned location,
                               int components) {
        const std::string file = fmt::format("attribute{}.bin", location);
        out.file(file, bytesOf(data));
        out.line(fmt::format("{} attribute {} {} {}", name, location, components, file));
    };
    attribute("aVertexPosition", mesh.positions, gpu::kPositionLocation, 3);
    if (layout == gpu::VertexLayout::Flat) {
        attribute("aFaceCentroid", arrays.faces.centroids, gpu::kFaceCentroidLocation, 3);
        attribute("aFaceNormal", arrays.faces.normals, gpu::kFaceNormalLocation, 3);
    } else {
        attribute("aVertexNormal", mesh.normals, gpu::kNormalLocation, 3);
    }
    if (!mesh.colors.empty()) attribute("aVertexColor", mesh.colors, gpu::kColorLocation, 4);
    if (arrays.indexed) {
        out.file("indices.bin", bytesOf(mesh.indices));
        out.line("index_buffer file indices.bin");
        out.line(fmt::format("draw_count int {}", mesh.indices.size()));
    } else {
        out.line(fmt::format("draw_count int {}", mesh.positions.size()));
    }
}

void writeInputs(const fs::path& dir, int width, int height) {
    const Scene scene = builtinScene();
    const Frame frame = builtinFrame(scene, width, height);
    const Draw draw = onlyDraw(scene);
    fs::create_directories(dir);
    Inputs out(dir);
    out.line(fmt::format(
        "# shadelab-bare inputs: the built-in scene at {}x{}, as gpu::Renderer draws it", width,
        height));
    writeFramebufferState(out, frame);

    // Renderer::drawInstance: the layout and the ShaderVariant, by the Renderer's own rules.
    const gpu::VertexLayout layout = gpu::vertexLayoutFor(frame, draw);
    const gpu::ShaderVariant variant = gpu::shaderVariantFor(frame, draw);
    writeProgram(out, variant);

    // The uniforms, in Renderer::drawInstance's order and conversions (double -> float).
    const InstanceMatrices matrices = instanceMatrices(frame, *draw.instance);
    writeMatrixUniforms(out, frame, matrices);
    writeLightUniforms(out, frame, variant);
    writeMaterialUniforms(out, frame, *draw.material);
    writeFaceCulling(out, *draw.material, matrices.mirrored);

    writeVertexArrays(out, draw, layout);
    out.finish();
}

} // namespace
} // namespace shadelab

int main(int argc, char** argv) {
    if (argc != 4) {
        std::fprintf(stderr, "usage: shadelab-bare-inputs OUTDIR WIDTH HEIGHT\n");
        return 1;
    }
    try {
        shadelab::writeInputs(argv[1], shadelab::parseSide(argv[2], "WIDTH"),
                              shadelab::parseSide(argv[3], "HEIGHT"));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "shadelab-bare-inputs: %s\n", e.what());
        return 1;
    }
    return 0;
}
