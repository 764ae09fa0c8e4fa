#include "gpu/shader_variant.h"

#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>

#include "core/error.h"
#include "core/files.h"
#include "gpu/shader_files.h"

namespace shadelab::gpu {

namespace {
// --shaders DIR, and the files read from it so far (a ShaderFile points into them).
struct LoadedShader {
    std::string name, text;
};
std::optional<std::filesystem::path> shaderDirectory;
std::map<std::string, std::unique_ptr<LoadedShader>, std::less<>> loadedShaders;
std::map<std::string, ShaderFile, std::less<>> loadedShaderViews;
} // namespace

void useShaderDirectory(const std::filesystem::path& directory) {
    std::error_code ec;
    if (!std::filesystem::is_directory(directory, ec))
        throw Error("--shaders {}: not a folder", directory.string());
    shaderDirectory = directory;
    loadedShaderViews.clear();
    loadedShaders.clear();
}

void useEmbeddedShaders() {
    shaderDirectory.reset();
    loadedShaderViews.clear();
    loadedShaders.clear();
}

std::string shaderLabel(std::string_view name) {
    return shaderDirectory ? (*shaderDirectory / name).string() : "shaders/" + std::string(name);
}

const ShaderFile& shaderFile(std::string_view name) {
    if (shaderDirectory) {
        if (auto it = loadedShaderViews.find(name); it != loadedShaderViews.end())
            return it->second;
        const std::filesystem::path path = *shaderDirectory / name;
        // A shader is source text: 1 MiB is far beyond any (and a FIFO is refused, not waited on).
        const std::vector<std::uint8_t> bytes =
            readRegularFile(path, 1u << 20, path.string() + ": shader file");
        auto& stored = loadedShaders[std::string(name)];
        stored = std::make_unique<LoadedShader>(
            LoadedShader{std::string(name), std::string(bytes.begin(), bytes.end())});
        return loadedShaderViews
            .emplace(std::string(name), ShaderFile{stored->name.c_str(), stored->text.c_str()})
            .first->second;
    }
    for (const ShaderFile& file : embeddedShaderFiles())
        if (name == file.name) return file;
    throw Error("shaders/{}: no such shader file in this build", name);
}

std::string ShaderVariant::defines() const {
    std::string out;
    out += fmt::format("#define NUM_LIGHTS {}\n", lightCount);
    if (spotLights) out += "#define HAS_SPOT_LIGHTS\n";
    if (textured) out += "#define HAS_TEXTURE\n";
    if (vertexColors) out += "#define HAS_VERTEX_COLOR\n";
    switch (alphaMode) {
    case AlphaMode::Opaque:
        out += "#define ALPHA_MODE_OPAQUE\n";
        break;
    case AlphaMode::Mask:
        out += "#define ALPHA_MODE_MASK\n";
        break;
    case AlphaMode::Blend:
        out += "#define ALPHA_MODE_BLEND\n";
        break;
    }
    out += fmt::format("#define FRAGMENT_PRECISION {}\n", toString(precision));
    if (interpolation == Interpolation::Screen) out += "#define SCREEN_SPACE_INTERPOLATION\n";
    if (specularGuard) out += "#define SPECULAR_GUARD\n";
    if (renormalizeNormal) out += "#define RENORMALIZE_NORMAL\n";
    if (!ambientTerm) out += "#define NO_AMBIENT\n";
    if (!diffuseTerm) out += "#define NO_DIFFUSE\n";
    if (!specularTerm) out += "#define NO_SPECULAR\n";
    if (!undefinedGuards) out += "#define LECTURE_UNGUARDED\n";
    if (normalsAsGiven) out += "#define NORMALS_AS_GIVEN\n";
    return out;
}

std::string vertexFileOf(ShadingMode mode) { return std::string(toString(mode)) + ".vert"; }
std::string fragmentFileOf(ShadingMode mode) { return std::string(toString(mode)) + ".frag"; }

namespace {

void appendFile(const std::string& name, StageSource& stage, int depth) {
    if (depth > 8) throw Error("{}: #include nested too deeply", shaderLabel(name));
    const int number = static_cast<int>(stage.files.size());
    stage.files.push_back(shaderLabel(name));
    stage.text += fmt::format("#line {} {}\n", number * kLinesPerFile + 1, number);
    std::istringstream lines(shaderFile(name).text);
    std::string line;
    int lineNumber = 0;
    static const std::regex include(R"(^\s*#\s*include\s+"([^"]+)\"\s*$)");
    while (std::getline(lines, line)) {
        ++lineNumber;
        std::smatch match;
        if (std::regex_match(line, match, include)) {
            appendFile(match[1].str(), stage, depth + 1);
            stage.text +=
                fmt::format("#line {} {}\n", number * kLinesPerFile + lineNumber + 1, number);
        } else {
            stage.text += line;
            stage.text += '\n';
        }
    }
}

} // namespace

StageSource assembleStage(const std::string& fileName, const ShaderVariant& variant) {
    StageSource stage;
    stage.files.push_back("<shadelab's generated #defines>");
    stage.text = "#version 300 es\n" + variant.defines();
    appendFile(fileName, stage, 0);
    return stage;
}

std::string StageSource::translateLog(const std::string& log) const {
    // Mesa writes "0:12(5): error: ..."; other drivers "ERROR: 0:12: ...". Mesa keeps #line's
    // line number but not its source-string number, so the file is read off the line number.
    static const std::regex location(R"((\d+):(\d+)([(:]))");
    std::string out;
    auto begin = std::sregex_iterator(log.begin(), log.end(), location);
    std::size_t last = 0;
    for (auto it = begin; it != std::sregex_iterator(); ++it) {
        const std::size_t line = std::stoul((*it)[2].str());
        const std::size_t number = line / kLinesPerFile;
        out += log.substr(last, it->position() - last);
        if (number > 0 && number < files.size())
            out += fmt::format("{}:{}{}", files[number], line % kLinesPerFile, (*it)[3].str());
        else
            out += it->str();
        last = it->position() + it->length();
    }
    out += log.substr(last);
    return out;
}

} // namespace shadelab::gpu
