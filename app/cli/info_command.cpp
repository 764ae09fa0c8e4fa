// shadelab info: what this shadelab is and what it can draw with, as eglinfo and glmark2's
// banner say it: the version, every backend with its driver's strings (or why it cannot start),
// Mesa's shader cache, and the libraries' versions. --json for scripts.
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include <CLI/Version.hpp>
#include <fmt/format.h>
#include <glm/detail/setup.hpp>
#include <nlohmann/json.hpp>

#include "cli/commands.h"
#include "cli/info.h"
#include "core/build_info.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/text.h"
#include "gpu/platform/context.h"
#include "gpu/platform/glfw_window.h"
#include "plot/canvas.h"

namespace shadelab::cli {
namespace fs = std::filesystem;
namespace {

using Facts = gpu::Context::Facts;

struct BackendInfo {
    std::string name;
    bool builtIn = true;
    bool available = false;
    std::string problem; // why it cannot draw here
    Facts facts;
};

// What a context made by `make` says of itself, or why it cannot start.
template <typename Make> BackendInfo probed(std::string name, bool builtIn, const Make& make) {
    BackendInfo info;
    info.name = std::move(name);
    info.builtIn = builtIn;
    try {
        info.facts = make()->facts();
        info.available = true;
    } catch (const Error& e) {
        info.problem = e.what();
    }
    return info;
}

// A backend this build lacks is refused by createHeadlessContext, with its reason.
BackendInfo gpuBackend(gpu::Backend backend) {
    return probed(gpu::toString(backend), gpu::backendCompiledIn(backend),
                  [&] { return gpu::createHeadlessContext(backend); });
}

// egl with each of Mesa's software drivers asked for by name, one after another (each context
// gone before the next: Mesa reads the driver when a display is initialised).
BackendInfo eglDriver(gpu::GlDriver driver) {
    return probed(fmt::format("egl:{}", gpu::toString(driver)), true,
                  [&] { return gpu::createEglContext(driver); });
}

// Mesa's on-disk shader cache, by Mesa's own rules (src/util/disk_cache_os.c): off when
// MESA_SHADER_CACHE_DISABLE is true; in $MESA_SHADER_CACHE_DIR, else $XDG_CACHE_HOME, else
// ~/.cache, each with mesa_shader_cache/ below it.
struct ShaderCache {
    bool enabled = true;
    std::string path;
    std::string why; // where the path came from, or why it is off
    std::uintmax_t bytes = 0, files = 0;
    bool exists = false;
};

ShaderCache shaderCache() {
    ShaderCache cache;
    const auto env = [](const char* name) -> std::string {
        const char* value = std::getenv(name);
        return value ? value : "";
    };
    const std::string disable = env("MESA_SHADER_CACHE_DISABLE");
    if (disable == "1" || disable == "true" || disable == "yes" || disable == "y") {
        cache.enabled = false;
        cache.why = "MESA_SHADER_CACHE_DISABLE=" + disable;
        return cache;
    }
    fs::path base;
    if (!env("MESA_SHADER_CACHE_DIR").empty()) {
        base = env("MESA_SHADER_CACHE_DIR");
        cache.why = "MESA_SHADER_CACHE_DIR";
    } else if (!env("XDG_CACHE_HOME").empty()) {
        base = env("XDG_CACHE_HOME");
        cache.why = "XDG_CACHE_HOME";
    } else {
        base = fs::path(env("HOME")) / ".cache";
        cache.why = "HOME";
    }
    const fs::path path = base / "mesa_shader_cache";
    cache.path = path.string();
    std::error_code ec;
    cache.exists = fs::is_directory(path, ec);
    if (cache.exists) {
        // Mesa bounds it (1 GiB by default): a walk of at most that many small files.
        for (auto it = fs::recursive_directory_iterator(
                 path, fs::directory_options::skip_permission_denied, ec);
             !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
            if (it->is_regular_file(ec)) {
                ++cache.files;
                cache.bytes += it->file_size(ec);
            }
        }
    }
    return cache;
}

// cairo, in bench's chart module: its version, or why the module cannot load (info still reports
// everything else).
std::string chartLibraryVersion() {
    try {
        return plot::canvasLibrary().version();
    } catch (const Error& e) {
        return std::string("unavailable: ") + e.what();
    }
}

Facts libraryVersions() {
    return {
        {"OpenImageIO", imageLibraryVersion()}, {"cairo", chartLibraryVersion()},
            {"libpng", pngLibraryVersion()}, {"GLFW", gpu::glfwVersionText()},
            {"tinygltf", SHADELAB_TINYGLTF_VERSION},
            {"GLM", fmt::format("{}.{}.{}.{}", GLM_VERSION_MAJOR, GLM_VERSION_MINOR,
                                GLM_VERSION_PATCH, GLM_VERSION_REVISION)},
            {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100,
                                FMT_VERSION % 100)},
            {"nlohmann-json",
             fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR,
                         NLOHMANN_JSON_VERSION_PATCH)},
            {"CLI11", CLI11_VERSION},
#if defined(__clang__)
        {
            "compiler", "clang " __clang_version__
        }
    };
#else
        {
            "compiler", "GCC " __VERSION__
        }
    };
#endif
}

std::string sizeText(std::uintmax_t bytes) {
    if (bytes < 1024 * 1024) return fmt::format("{:.0f} KiB", static_cast<double>(bytes) / 1024.0);
    return fmt::format("{:.1f} MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
}

} // namespace

nlohmann::ordered_json systemInfo() {
    nlohmann::ordered_json out;
    out["shadelab"] = {{"version", shadelabVersion()}, {"commit", shadelabCommit()}};
    for (const BackendInfo& b : {gpuBackend(gpu::Backend::Egl), eglDriver(gpu::GlDriver::Llvmpipe),
                                 eglDriver(gpu::GlDriver::Softpipe), eglDriver(gpu::GlDriver::Zink),
                                 gpuBackend(gpu::Backend::Osmesa)}) {
        nlohmann::ordered_json entry = {{"built_in", b.builtIn}, {"available", b.available}};
        if (!b.problem.empty()) entry["problem"] = b.problem;
        for (const auto& [key, value] : b.facts)
            entry["facts"][key] = value;
        out["backends"][b.name] = entry;
    }
    out["backends"]["cpu"] = {
        {"built_in", true},
        {"available", true},
        {"description",
         "shadelab's reference pipeline: GL's rules on the CPU, in double, float or half"}};
    out["backends"]["exact"] = {
        {"built_in", true},
        {"available", true},
        {"description", "ray-cast analytic surfaces in double (--procedural scenes)"}};
    const ShaderCache cache = shaderCache();
    out["shader_cache"] = {{"enabled", cache.enabled}, {"from", cache.why}};
    if (cache.enabled)
        out["shader_cache"].update({{"path", cache.path},
                                    {"exists", cache.exists},
                                    {"files", cache.files},
                                    {"bytes", cache.bytes}});
    out["shaders"] = "built in (--shaders DIR reads edited copies)";
    for (const auto& [name, version] : libraryVersions())
        out["libraries"][name] = version;
    return out;
}

namespace {

struct InfoCommand {
    bool json = false;

    int run() const {
        const nlohmann::ordered_json info = systemInfo();
        // Paths and driver strings are bytes from the system: nlohmann escapes control
        // characters, and replaces invalid UTF-8 rather than throwing.
        if (json) {
            std::cout << info.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace)
                      << '\n';
            return kExitOk;
        }
        const auto text = [](const nlohmann::ordered_json& value) {
            return printable(value.get<std::string>());
        };
        std::cout << versionLine() << '\n';
        for (const auto& [name, backend] : info["backends"].items()) {
            std::cout << '\n'
                      << name << ": "
                      << (backend["available"].get<bool>() ? std::string("available")
                                                           : text(backend["problem"]))
                      << '\n';
            if (backend.contains("description"))
                std::cout << "    " << text(backend["description"]) << '\n';
            if (backend.contains("facts"))
                for (const auto& [key, value] : backend["facts"].items())
                    std::cout << fmt::format("    {:<28} {}\n", key + ":", text(value));
        }
        const nlohmann::ordered_json& cache = info["shader_cache"];
        std::cout << "\nMesa shader cache: ";
        if (!cache["enabled"].get<bool>())
            std::cout << "off (" << text(cache["from"]) << ")\n";
        else
            std::cout << text(cache["path"]) << " (from " << text(cache["from"]) << "), "
                      << (cache["exists"].get<bool>()
                              ? fmt::format("{} files, {}", cache["files"].get<std::uintmax_t>(),
                                            sizeText(cache["bytes"].get<std::uintmax_t>()))
                              : std::string("not created yet"))
                      << '\n';
        std::cout << "shaders: " << text(info["shaders"]) << "\n\nlibraries:\n";
        for (const auto& [name, version] : info["libraries"].items())
            std::cout << fmt::format("    {:<14} {}\n", name + ":", text(version));
        return kExitOk;
    }
};

} // namespace

Command addInfoCommand(CLI::App& app) {
    auto command = std::make_shared<InfoCommand>();
    CLI::App* sub = app.add_subcommand(
        "info",
        "what this shadelab can draw with: its backends and their GL drivers, Mesa's shader "
        "cache, the library versions");
    sub->add_flag("--json", command->json, "print it as one JSON object");
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
