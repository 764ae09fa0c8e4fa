#pragma once
// The backends shadelab draws with, by name: the GPU paths (Mesa through EGL, with the driver
// Mesa picks or one of its software drivers named: egl:llvmpipe, egl:softpipe, egl:zink; and
// OSMesa, which is llvmpipe), the CPU reference and the exact ray caster. The one parser of
// backend names, with the one wording every command's refusal uses.
#include <string>
#include <string_view>
#include <vector>

#include "gpu/platform/context.h"

namespace shadelab::render {

enum class BackendKind { Egl, EglLlvmpipe, EglSoftpipe, EglZink, Osmesa, Cpu, Exact };

// "egl", "egl:llvmpipe", "egl:softpipe", "egl:zink", "osmesa", "cpu", "exact"
const char* toString(BackendKind kind);
const std::vector<std::string>& backendNames(); // in that order
bool isGpu(BackendKind kind);                   // the egl ones and osmesa
bool isEgl(BackendKind kind);                   // egl and egl:DRIVER
// The platform and the Mesa driver a GPU backend asks for (Default for egl and osmesa).
gpu::Backend gpuBackendOf(BackendKind kind);
gpu::GlDriver glDriverOf(BackendKind kind);

// Throws Error "OPTION: 'eglx' is not one of egl, egl:llvmpipe, ..., cpu or exact; did you mean
// 'egl'?" (core's notOneOf: the CLI's validator of --backend words it the same way).
BackendKind parseBackendName(std::string_view name, std::string_view option);

} // namespace shadelab::render
