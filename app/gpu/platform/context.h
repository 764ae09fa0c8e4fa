#pragma once
// A current GL ES 3 context and its function table. Contexts only: creating one, making it
// current, loading its entry points. Rendering lives in gpu/renderer.h, which works the same
// on every context (headless EGL, OSMesa, the viewer's GLFW window).
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gpu/gl_api.h"

namespace shadelab::gpu {

enum class Backend { Egl, Osmesa };
const char* toString(Backend backend);
// Whether this build has the backend (OSMesa is optional: Mesa 25.1 removed it).
bool backendCompiledIn(Backend backend);

class Context {
public:
    virtual ~Context() = default;
    const GlApi& gl() const { return gl_; }
    virtual const char* backendName() const = 0;
    // Makes this context current on the calling thread. Needed whenever a process holds more
    // than one: Mesa's EGL and OSMesa share one current context (libglapi), so creating an
    // OSMesa context silently redirects every later call of the EGL one. Throws Error.
    virtual void makeCurrent() const = 0;
    // "OpenGL ES 3.2 Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
    std::string description() const;
    // What the driver says about itself, as eglinfo and glmark2 print it: GL_VENDOR,
    // GL_RENDERER, GL_VERSION, GL_SHADING_LANGUAGE_VERSION, then the platform's own
    // (EGL_VENDOR, EGL_VERSION, the EGL platform; OSMesa's version). Needs it current.
    using Facts = std::vector<std::pair<std::string, std::string>>;
    Facts facts() const;

protected:
    virtual Facts platformFacts() const { return {}; }
    GlApi gl_;
};

// A headless context, made current on the calling thread (a second one replaces it: see
// makeCurrent()). Throws Error in one line if the
// backend cannot start, naming the other backend to try.
std::unique_ptr<Context> createHeadlessContext(Backend backend);

// Mesa's software drivers for the EGL backend (docs/DESIGN.md "Open work", issue 41): Default is
// whatever the environment picks (llvmpipe unless GALLIUM_DRIVER says otherwise); the others
// are asked for when the display is initialised (Mesa reads the driver then, per display) and
// checked against GL_RENDERER.
enum class GlDriver { Default, Llvmpipe, Softpipe, Zink };
const char* toString(GlDriver driver); // "", "llvmpipe", "softpipe", "zink"
// Whether GL_RENDERER names the driver ("zink (llvmpipe (LLVM 15.0.6, 256 bits))" is zink).
bool rendererIs(GlDriver driver, std::string_view renderer);

std::unique_ptr<Context> createEglContext(GlDriver driver = GlDriver::Default);
std::unique_ptr<Context> createOsmesaContext();

} // namespace shadelab::gpu
