#include "gpu/program.h"

#include <vector>

#include "core/error.h"
#include "core/text.h"
#include "gpu/shader_files.h"

namespace shadelab::gpu {
namespace {

// A driver log as one line: its first error (or first line), and how many lines followed.
std::string firstError(const std::string& log) {
    const std::vector<std::string> lines = nonEmptyLines(log);
    if (lines.empty()) return "the driver gave no log";
    std::size_t first = 0;
    while (first < lines.size() && lines[first].find("error") == std::string::npos)
        ++first;
    if (first == lines.size()) first = 0;
    return lines.size() == 1
               ? lines[first]
               : fmt::format("{} ({} more log lines)", lines[first], lines.size() - 1);
}

} // namespace

GLuint compileShaderStage(const GlApi& gl, GLenum stage, const std::string& file,
                          const ShaderVariant& variant) {
    const StageSource source = assembleStage(file, variant);
    const GLuint shader = gl.CreateShader(stage);
    const char* text = source.text.c_str();
    gl.ShaderSource(shader, 1, &text, nullptr);
    gl.CompileShader(shader);
    GLint ok = GL_FALSE;
    gl.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        gl.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
        gl.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
        gl.DeleteShader(shader);
        throw Error("{}: does not compile: {}", shaderLabel(file),
                    firstError(source.translateLog(log.data())));
    }
    return shader;
}

GLuint buildProgram(const GlApi& gl, const std::string& vertexFile, const std::string& fragmentFile,
                    const ShaderVariant& variant) {
    const GLuint vertex = compileShaderStage(gl, GL_VERTEX_SHADER, vertexFile, variant);
    GLuint fragment = 0;
    try {
        fragment = compileShaderStage(gl, GL_FRAGMENT_SHADER, fragmentFile, variant);
    } catch (...) {
        gl.DeleteShader(vertex);
        throw;
    }
    const GLuint program = gl.CreateProgram();
    gl.AttachShader(program, vertex);
    gl.AttachShader(program, fragment);
    // Names a program does not declare are ignored, so every program binds the full set.
    gl.BindAttribLocation(program, kPositionLocation, "aVertexPosition");
    gl.BindAttribLocation(program, kNormalLocation, "aVertexNormal");
    gl.BindAttribLocation(program, kTexCoordLocation, "aTextureCoordinates");
    gl.BindAttribLocation(program, kColorLocation, "aVertexColor");
    gl.BindAttribLocation(program, kFaceCentroidLocation, "aFaceCentroid");
    gl.BindAttribLocation(program, kFaceNormalLocation, "aFaceNormal");
    gl.LinkProgram(program);
    gl.DeleteShader(vertex); // the program keeps them alive
    gl.DeleteShader(fragment);
    GLint ok = GL_FALSE;
    gl.GetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        gl.GetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::vector<char> log(static_cast<std::size_t>(std::max(length, 1)));
        gl.GetProgramInfoLog(program, static_cast<GLsizei>(log.size()), nullptr, log.data());
        gl.DeleteProgram(program);
        throw Error("{} + {}: do not link: {}", shaderLabel(vertexFile), shaderLabel(fragmentFile),
                    firstError(log.data()));
    }
    return program;
}

Program::Program(const GlApi& gl, const ShaderVariant& variant) : gl_(gl), variant_(variant) {
    program_ = buildProgram(gl, vertexFileOf(variant.mode), fragmentFileOf(variant.mode), variant);
    const auto location = [&](const char* name) { return gl.GetUniformLocation(program_, name); };
    uniforms_.mvMatrix = location("uMVMatrix");
    uniforms_.pMatrix = location("uPMatrix");
    uniforms_.nMatrix = location("uNMatrix");
    uniforms_.ambientLightColor = location("uAmbientLightColor");
    uniforms_.lightPosition = location("uLightPosition");
    uniforms_.diffuseLightColor = location("uDiffuseLightColor");
    uniforms_.specularLightColor = location("uSpecularLightColor");
    uniforms_.spotDirection = location("uSpotDirection");
    uniforms_.spotScaleOffset = location("uSpotScaleOffset");
    uniforms_.shininess = location("uShininess");
    uniforms_.baseColorFactor = location("uBaseColorFactor");
    uniforms_.sampler = location("uSampler");
    uniforms_.alphaCutoff = location("uAlphaCutoff");
    gl.check("linking the shader program");
}

Program::~Program() {
    if (program_) gl_.DeleteProgram(program_);
}

} // namespace shadelab::gpu
