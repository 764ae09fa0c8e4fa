#include "render/backend.h"

#include "core/error.h"
#include "core/suggest.h"

namespace shadelab::render {
namespace {
constexpr BackendKind kAllBackends[] = {
    BackendKind::Egl,    BackendKind::EglLlvmpipe, BackendKind::EglSoftpipe, BackendKind::EglZink,
    BackendKind::Osmesa, BackendKind::Cpu,         BackendKind::Exact};
} // namespace

const char* toString(BackendKind kind) {
    switch (kind) {
    case BackendKind::Egl:
        return "egl";
    case BackendKind::EglLlvmpipe:
        return "egl:llvmpipe";
    case BackendKind::EglSoftpipe:
        return "egl:softpipe";
    case BackendKind::EglZink:
        return "egl:zink";
    case BackendKind::Osmesa:
        return "osmesa";
    case BackendKind::Cpu:
        return "cpu";
    case BackendKind::Exact:
        return "exact";
    }
    return "?";
}

const std::vector<std::string>& backendNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> all;
        for (BackendKind kind : kAllBackends)
            all.emplace_back(toString(kind));
        return all;
    }();
    return names;
}

bool isEgl(BackendKind kind) {
    return kind == BackendKind::Egl || kind == BackendKind::EglLlvmpipe ||
           kind == BackendKind::EglSoftpipe || kind == BackendKind::EglZink;
}

bool isGpu(BackendKind kind) { return isEgl(kind) || kind == BackendKind::Osmesa; }

gpu::Backend gpuBackendOf(BackendKind kind) {
    return kind == BackendKind::Osmesa ? gpu::Backend::Osmesa : gpu::Backend::Egl;
}

gpu::GlDriver glDriverOf(BackendKind kind) {
    switch (kind) {
    case BackendKind::EglLlvmpipe:
        return gpu::GlDriver::Llvmpipe;
    case BackendKind::EglSoftpipe:
        return gpu::GlDriver::Softpipe;
    case BackendKind::EglZink:
        return gpu::GlDriver::Zink;
    default:
        return gpu::GlDriver::Default;
    }
}

BackendKind parseBackendName(std::string_view name, std::string_view option) {
    if (const std::string problem = notOneOf(name, backendNames()); !problem.empty())
        throw Error("{}: {}", option, problem);
    for (BackendKind kind : kAllBackends)
        if (name == toString(kind)) return kind;
    return BackendKind::Egl; // unreachable: every name was matched above
}

} // namespace shadelab::render
