#pragma once
// The GLSL files of shaders/, built into the binary by cmake/EmbedShaders.cmake.
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace shadelab::gpu {

struct ShaderFile {
    const char* name; // file name in shaders/, e.g. "phong.frag"
    const char* text;
};

std::span<const ShaderFile> embeddedShaderFiles();

// Throws Error if there is no such file.
const ShaderFile& shaderFile(std::string_view name);

// `--shaders DIR`: read the shader files from DIR instead of the built-in copies, so a person
// can edit a shader and see the result without rebuilding. Files are read on first use.
void useShaderDirectory(const std::filesystem::path& directory);
void useEmbeddedShaders(); // back to the built-in copies

// How logs and errors name a shader file: "shaders/phong.frag", or its path under DIR.
std::string shaderLabel(std::string_view name);

} // namespace shadelab::gpu
