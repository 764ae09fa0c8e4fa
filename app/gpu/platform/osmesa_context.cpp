// OSMesa: Mesa's off-screen interface, a desktop GL core-profile context on llvmpipe. It runs
// the same GLSL ES 3.00 shaders (GL 4.3 / ARB_ES3_compatibility accept #version 300 es). The
// 1x1 colour buffer OSMesa insists on is never drawn to: the renderer uses its own FBO.
//
// libOSMesa is opened when the first OSMesa context is made, not linked: it brings libLLVM and
// libz3, tens of milliseconds of loading that every other command would pay (docs/DESIGN.md,
// "Start-up").
#include <string>

#include <GL/osmesa.h>

#include "core/dynamic_library.h"
#include "core/error.h"
#include "gpu/platform/context.h"

namespace shadelab::gpu {
namespace {

// The four OSMesa functions shadelab calls, from the library opened once.
struct OsmesaApi {
    decltype(&::OSMesaCreateContextAttribs) createContextAttribs;
    decltype(&::OSMesaMakeCurrent) makeCurrent;
    decltype(&::OSMesaDestroyContext) destroyContext;
    decltype(&::OSMesaGetProcAddress) getProcAddress;
};

const OsmesaApi& osmesa() {
    static const OsmesaApi api = [] {
        const DynamicLibrary library =
            DynamicLibrary::open(SHADELAB_OSMESA_SONAME, "--backend osmesa", "libosmesa6");
        return OsmesaApi{
            library.function<decltype(&::OSMesaCreateContextAttribs)>("OSMesaCreateContextAttribs"),
            library.function<decltype(&::OSMesaMakeCurrent)>("OSMesaMakeCurrent"),
            library.function<decltype(&::OSMesaDestroyContext)>("OSMesaDestroyContext"),
            library.function<decltype(&::OSMesaGetProcAddress)>("OSMesaGetProcAddress")};
    }();
    return api;
}

class OsmesaContext final : public Context {
public:
    OsmesaContext() {
        const int attributes[] = {OSMESA_FORMAT,
                                  OSMESA_RGBA,
                                  OSMESA_DEPTH_BITS,
                                  0,
                                  OSMESA_PROFILE,
                                  OSMESA_CORE_PROFILE,
                                  OSMESA_CONTEXT_MAJOR_VERSION,
                                  4,
                                  OSMESA_CONTEXT_MINOR_VERSION,
                                  3,
                                  0};
        context_ = osmesa().createContextAttribs(attributes, nullptr);
        if (!context_)
            throw Error("--backend osmesa: cannot create an OSMesa GL 4.3 core context; try "
                        "--backend egl");
        if (!osmesa().makeCurrent(context_, &pixel_, GL_UNSIGNED_BYTE, 1, 1))
            throw Error(
                "--backend osmesa: cannot make the OSMesa context current; try --backend egl");
        gl_.load(
            [](const char* name) { return reinterpret_cast<void*>(osmesa().getProcAddress(name)); },
            "--backend osmesa");
    }

    ~OsmesaContext() override {
        if (context_) osmesa().destroyContext(context_);
    }

    const char* backendName() const override { return "osmesa"; }

    void makeCurrent() const override {
        if (!osmesa().makeCurrent(context_, &pixel_, GL_UNSIGNED_BYTE, 1, 1))
            throw Error("--backend osmesa: cannot make the OSMesa context current again");
    }

private:
    Facts platformFacts() const override {
        return {{"OSMesa", std::to_string(OSMESA_MAJOR_VERSION) + "." +
                               std::to_string(OSMESA_MINOR_VERSION) + "." +
                               std::to_string(OSMESA_PATCH_VERSION) +
                               " (GL 4.3 core profile context)"}};
    }

    OSMesaContext context_ = nullptr;
    mutable unsigned int pixel_ = 0; // OSMesa's 1x1 buffer (written through a non-const pointer)
};

} // namespace

std::unique_ptr<Context> createOsmesaContext() { return std::make_unique<OsmesaContext>(); }

} // namespace shadelab::gpu
