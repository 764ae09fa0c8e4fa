#pragma once
// A linked GL program for one ShaderVariant, with the locations of the lecture's uniforms.
#include "gpu/gl_api.h"
#include "gpu/shader_variant.h"

namespace shadelab::gpu {

struct ProgramUniforms {
    GLint mvMatrix = -1;          // uMVMatrix
    GLint pMatrix = -1;           // uPMatrix
    GLint nMatrix = -1;           // uNMatrix
    GLint ambientLightColor = -1; // uAmbientLightColor
    GLint lightPosition = -1;     // uLightPosition[NUM_LIGHTS]
    GLint diffuseLightColor = -1; // uDiffuseLightColor[NUM_LIGHTS]
    GLint specularLightColor = -1;
    GLint spotDirection = -1;
    GLint spotScaleOffset = -1;
    GLint shininess = -1;       // uShininess
    GLint baseColorFactor = -1; // uBaseColorFactor
    GLint sampler = -1;         // uSampler
    GLint alphaCutoff = -1;     // uAlphaCutoff
};

// Compiles one stage of `file` (shaders/) specialised for `variant`; throws Error with the
// file, line and the driver's first error.
GLuint compileShaderStage(const GlApi& gl, GLenum stage, const std::string& file,
                          const ShaderVariant& variant);

// Compiles both stages, binds the shared attribute locations, links; throws Error with the
// files and the driver's first error.
GLuint buildProgram(const GlApi& gl, const std::string& vertexFile, const std::string& fragmentFile,
                    const ShaderVariant& variant);

class Program {
public:
    // Compiles and links; throws Error with the file, line and the driver's log on failure.
    Program(const GlApi& gl, const ShaderVariant& variant);
    ~Program();
    Program(const Program&) = delete;
    Program& operator=(const Program&) = delete;

    GLuint id() const { return program_; }
    const ProgramUniforms& uniforms() const { return uniforms_; }
    const ShaderVariant& variant() const { return variant_; }

private:
    const GlApi& gl_;
    ShaderVariant variant_;
    GLuint program_ = 0;
    ProgramUniforms uniforms_;
};

} // namespace shadelab::gpu
