#include "core/dynamic_library.h"

#include <cstdlib>
#include <filesystem>
#include <vector>

#include <dlfcn.h>
#include <link.h>

#include "core/error.h"

namespace shadelab {
namespace {

// RTLD_NOW: a missing symbol shows here, in one line, not as a crash in the middle of a frame.
// RTLD_LOCAL: its symbols do not leak into the libraries opened after it.
constexpr int kOpenFlags = RTLD_NOW | RTLD_LOCAL;

// The folders the dynamic linker searches for the program's own libraries, its RUNPATH
// among them ($ORIGIN expanded). dlopen by name searches the RUNPATH of the object that calls
// it; where a sanitizer's runtime wraps dlopen, that caller is the runtime, so shadelab's
// module would not be found by name alone.
std::vector<std::string> programSearchPath() {
    void* program = ::dlopen(nullptr, RTLD_NOW);
    Dl_serinfo size;
    if (!program || ::dlinfo(program, RTLD_DI_SERINFOSIZE, &size) != 0) return {};
    std::vector<char> storage(size.dls_size);
    auto* info = reinterpret_cast<Dl_serinfo*>(storage.data());
    if (::dlinfo(program, RTLD_DI_SERINFOSIZE, info) != 0 ||
        ::dlinfo(program, RTLD_DI_SERINFO, info) != 0)
        return {};
    std::vector<std::string> folders;
    for (unsigned i = 0; i < info->dls_cnt; ++i)
        folders.emplace_back(info->dls_serpath[i].dls_name);
    return folders;
}

} // namespace

DynamicLibrary DynamicLibrary::open(const std::string& soname, const std::string& what,
                                    const std::string& package) {
    void* handle = ::dlopen(soname.c_str(), kOpenFlags);
    std::string reason;
    if (!handle) {
        const char* error = ::dlerror();
        reason = error ? error : "unknown reason";
        for (const std::string& folder : programSearchPath()) {
            const std::filesystem::path candidate = std::filesystem::path(folder) / soname;
            std::error_code ec;
            if (!std::filesystem::exists(candidate, ec)) continue;
            handle = ::dlopen(candidate.c_str(), kOpenFlags);
            if (handle) break;
            error = ::dlerror();
            reason = error ? error : "unknown reason"; // found but broken: say why
        }
    }
    if (!handle) throw Error("{}: cannot load {}: {} (install {})", what, soname, reason, package);
    return DynamicLibrary(handle, soname, what);
}

void* DynamicLibrary::symbol(const char* name) const {
    ::dlerror();
    void* address = ::dlsym(handle_, name);
    if (!address) throw Error("{}: {} has no function {}", what_, soname_, name);
    return address;
}

} // namespace shadelab
