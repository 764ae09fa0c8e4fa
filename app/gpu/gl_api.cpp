#include "gpu/gl_api.h"

#include "core/error.h"

namespace shadelab::gpu {

void GlApi::load(GetProcAddress getProcAddress, const std::string& backendName) {
#define SHADELAB_GL_LOAD(type, name)                                                           \
    name = reinterpret_cast<type>(getProcAddress("gl" #name));                                 \
    if (!name) throw Error("{}: the GL context has no gl" #name, backendName);
    SHADELAB_GL_FUNCTIONS(SHADELAB_GL_LOAD)
#undef SHADELAB_GL_LOAD
}

namespace {
const char* errorName(GLenum error) {
    switch (error) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "unknown";
    }
}
} // namespace

void GlApi::check(const char* what) const {
    const GLenum error = GetError();
    if (error != GL_NO_ERROR) throw Error("{}: GL error 0x{:04x} ({})", what, error, errorName(error));
}

} // namespace shadelab::gpu
