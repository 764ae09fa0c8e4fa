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

const char* toString(GlDriver driver) {
    switch (driver) {
    case GlDriver::Llvmpipe:
        return "llvmpipe";
    case GlDriver::Softpipe:
        return "softpipe";
    case GlDriver::Zink:
        return "zink";
    case GlDriver::Default:
        break;
    }
    return "";
}

bool rendererIs(GlDriver driver, std::string_view renderer) {
    const std::string_view name = toString(driver);
    return renderer.starts_with(name) &&
           (renderer.size() == name.size() || renderer[name.size()] == ' ');
}

namespace {
std::string glString(const GlApi& gl, GLenum name) {
    const GLubyte* s = gl.GetString(name);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
}
} // namespace

std::string Context::description() const {
    return glString(gl_, GL_VERSION) + ", " + glString(gl_, GL_RENDERER);
}

Context::Facts Context::facts() const {
    Facts all = {{"GL_VENDOR", glString(gl_, GL_VENDOR)},
                 {"GL_RENDERER", glString(gl_, GL_RENDERER)},
                 {"GL_VERSION", glString(gl_, GL_VERSION)},
                 {"GL_SHADING_LANGUAGE_VERSION", glString(gl_, GL_SHADING_LANGUAGE_VERSION)}};
    for (auto& fact : platformFacts())
        all.push_back(std::move(fact));
    return all;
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
