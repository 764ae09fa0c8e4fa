#pragma once
// The backends shadelab draws with, by name: the two GPU paths (Mesa's llvmpipe through EGL or
// OSMesa), the CPU reference and the exact ray caster. The one parser of backend names, with
// the one wording every command's refusal uses.
#include <string>
#include <string_view>
#include <vector>

namespace shadelab::render {

enum class BackendKind { Egl, Osmesa, Cpu, Exact };

const char* toString(BackendKind kind);         // "egl", "osmesa", "cpu", "exact"
const std::vector<std::string>& backendNames(); // in that order
bool isGpu(BackendKind kind);                   // egl, osmesa

// Throws Error "OPTION: 'eglx' is not one of egl, osmesa, cpu or exact; did you mean 'egl'?"
// (core's notOneOf: the CLI's validator of --backend words it the same way).
BackendKind parseBackendName(std::string_view name, std::string_view option);

} // namespace shadelab::render
