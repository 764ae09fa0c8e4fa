#include "gpu/gl_api.h"

#include <cstring>

#include "core/error.h"

namespace shadelab::gpu {

namespace {

// The last error message KHR_debug delivered on this thread (synchronous output: the message
// arrives inside the call that caused it).
thread_local std::string lastDebugError;

void GL_APIENTRY onDebugMessage(GLenum /*source*/, GLenum type, GLuint /*id*/, GLenum /*severity*/,
                                GLsizei length, const GLchar* message, const void* /*user*/) {
    if (type != GL_DEBUG_TYPE_ERROR || !message) return;
    lastDebugError.assign(message,
                          length > 0 ? static_cast<std::size_t>(length) : std::strlen(message));
}

} // namespace

void GlApi::load(GetProcAddress getProcAddress, const std::string& backendName) {
#define SHADELAB_GL_LOAD(type, name)                                                               \
    name = reinterpret_cast<type>(getProcAddress("gl" #name));                                     \
    if (!name) throw Error("{}: the GL context has no gl" #name, backendName);
    SHADELAB_GL_FUNCTIONS(SHADELAB_GL_LOAD)
#undef SHADELAB_GL_LOAD
    // Core in GL ES 3.2 / GL 4.3 without a suffix; GL_KHR_debug's name on older contexts.
    const auto* version = reinterpret_cast<const char*>(GetString(GL_VERSION));
    const std::string versionText = version ? version : "";
    const bool es32 = versionText.rfind("OpenGL ES 3.2", 0) == 0;
    const bool gl43 = !versionText.empty() && versionText[0] >= '4' &&
                      (versionText[0] > '4' || (versionText.size() > 2 && versionText[2] >= '3'));
    if (es32 || gl43)
        DebugMessageCallback = reinterpret_cast<PFNGLDEBUGMESSAGECALLBACKPROC>(
            getProcAddress("glDebugMessageCallback"));
    if (DebugMessageCallback) {
        Enable(GL_DEBUG_OUTPUT); // off by default outside debug contexts
        Enable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
        DebugMessageCallback(onDebugMessage, nullptr);
    }
    while (GetError() != GL_NO_ERROR) {
    }
    lastDebugError.clear();
}

namespace {
const char* errorName(GLenum error) {
    switch (error) {
    case GL_INVALID_ENUM:
        return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
        return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
        return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
        return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
        return "GL_OUT_OF_MEMORY";
    default:
        return "unknown";
    }
}
} // namespace

void GlApi::check(const char* what) const {
    const GLenum error = GetError();
    if (error == GL_NO_ERROR) return;
    std::string detail = lastDebugError.empty() ? "" : ": " + lastDebugError;
    lastDebugError.clear();
    while (GetError() != GL_NO_ERROR) { // report the first, drop the rest
    }
    throw Error("{}: GL error 0x{:04x} ({}){}", what, error, errorName(error), detail);
}

} // namespace shadelab::gpu
