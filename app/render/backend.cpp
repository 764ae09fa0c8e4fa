#include "render/backend.h"

#include "core/error.h"
#include "core/suggest.h"

namespace shadelab::render {

const char* toString(BackendKind kind) {
    switch (kind) {
    case BackendKind::Egl:
        return "egl";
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
    static const std::vector<std::string> names = {"egl", "osmesa", "cpu", "exact"};
    return names;
}

bool isGpu(BackendKind kind) { return kind == BackendKind::Egl || kind == BackendKind::Osmesa; }

BackendKind parseBackendName(std::string_view name, std::string_view option) {
    if (const std::string problem = notOneOf(name, backendNames()); !problem.empty())
        throw Error("{}: {}", option, problem);
    for (BackendKind kind :
         {BackendKind::Egl, BackendKind::Osmesa, BackendKind::Cpu, BackendKind::Exact})
        if (name == toString(kind)) return kind;
    return BackendKind::Egl; // unreachable: every name was matched above
}

} // namespace shadelab::render
