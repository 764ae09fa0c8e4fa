#pragma once
// The GLSL files of shaders/, built into the binary by cmake/EmbedShaders.cmake.
#include <span>
#include <string_view>

namespace shadelab::gpu {

struct ShaderFile {
    const char* name; // file name in shaders/, e.g. "phong.frag"
    const char* text;
};

std::span<const ShaderFile> embeddedShaderFiles();

// Throws Error if there is no such file.
const ShaderFile& shaderFile(std::string_view name);

} // namespace shadelab::gpu
