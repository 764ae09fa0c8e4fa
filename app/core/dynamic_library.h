#pragma once
// A shared library opened at run time (dlopen), for what only some commands need: OpenImageIO
// behind shadelab's image module, OSMesa, GLFW. A library linked to the binary is loaded and
// relocated at every start, whether the command uses it or not (docs/DESIGN.md, "Start-up").
#include <string>

namespace shadelab {

class DynamicLibrary {
public:
    // Opens `soname` (e.g. "libOSMesa.so.8") the way the dynamic linker finds a library: the
    // binary's RUNPATH, LD_LIBRARY_PATH, the system's folders. Throws Error "WHAT: cannot load
    // SONAME: REASON (PACKAGE)"; `package` names what to install. The library stays loaded
    // until the process exits (the libraries shadelab opens keep threads and static state).
    static DynamicLibrary open(const std::string& soname, const std::string& what,
                               const std::string& package);

    // The address of `name`; throws Error naming the library and the symbol when it lacks it.
    void* symbol(const char* name) const;

    template <typename Function> Function function(const char* name) const {
        return reinterpret_cast<Function>(symbol(name));
    }

    const std::string& soname() const { return soname_; }

private:
    DynamicLibrary(void* handle, std::string soname, std::string what)
        : handle_(handle), soname_(std::move(soname)), what_(std::move(what)) {}

    void* handle_ = nullptr;
    std::string soname_, what_;
};

// One of shadelab's own modules (libshadelab-oiio.so, libshadelab-cairo.so), found beside the
// binary through its RUNPATH: opened, and its one entry point called for the interface it
// implements. The entry's name carries the interface's version. Throws Error as open() does.
template <typename Interface>
Interface* openModule(const std::string& soname, const std::string& what, const char* entry) {
    const DynamicLibrary module = DynamicLibrary::open(soname, what, "shadelab, built whole");
    using Entry = Interface* (*)();
    return module.function<Entry>(entry)();
}

} // namespace shadelab
