#include "gpu/platform/context.h"

#include "core/error.h"

namespace shadelab::gpu {

const char* toString(Backend backend) { return backend == Backend::Egl ? "egl" : "osmesa"; }

bool backendCompiledIn([[maybe_unused]] Backend backend) {
#ifdef SHADELAB_HAVE_OSMESA
    return true;
#else
    return backend == Backend::Egl;
#endif
}

std::string Context::description() const {
    const auto text = [&](GLenum name) {
        const GLubyte* s = gl_.GetString(name);
        return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
    };
    return text(GL_VERSION) + ", " + text(GL_RENDERER);
}

std::unique_ptr<Context> createHeadlessContext(Backend backend) {
    if (backend == Backend::Egl) return createEglContext();
#ifdef SHADELAB_HAVE_OSMESA
    return createOsmesaContext();
#else
    throw Error("--backend osmesa: this build has no OSMesa (Mesa removed it in 25.1); use "
                "--backend egl");
#endif
}

} // namespace shadelab::gpu
