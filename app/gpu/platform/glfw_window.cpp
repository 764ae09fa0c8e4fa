#include "gpu/platform/glfw_window.h"

#include <cstdlib>
#include <string>

#include "core/error.h"
#include "gpu/platform/driver_environment.h"
#include "gpu/platform/glfw_api.h"

namespace shadelab::gpu {
namespace {

// GLFW reports errors through a callback; the last one goes into the thrown Error.
std::string lastGlfwError;
void recordGlfwError(int /*code*/, const char* description) {
    lastGlfwError = description ? description : "unknown GLFW error";
}

bool environmentSet(const char* name) {
    const char* value = std::getenv(name);
    return value && *value;
}

GLFWwindow* createWindow(const std::string& title, int width, int height, int creationApi) {
    glfwApi().DefaultWindowHints();
    glfwApi().WindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
    glfwApi().WindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwApi().WindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
    glfwApi().WindowHint(GLFW_CONTEXT_CREATION_API, creationApi);
    // The same depth precision as the off-screen framebuffer of `render` (DEPTH_COMPONENT24).
    glfwApi().WindowHint(GLFW_DEPTH_BITS, 24);
    glfwApi().WindowHint(GLFW_RED_BITS, 8);
    glfwApi().WindowHint(GLFW_GREEN_BITS, 8);
    glfwApi().WindowHint(GLFW_BLUE_BITS, 8);
    glfwApi().WindowHint(GLFW_SAMPLES, 0); // no multisampling: render's images have none
    glfwApi().WindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    return glfwApi().CreateWindow(width, height, title.c_str(), nullptr, nullptr);
}

} // namespace

GlfwWindow::GlfwWindow(const std::string& title, int width, int height,
                       std::optional<GlDriver> eglDriver) {
    // Read by Mesa when GLFW initialises EGL, in the window's creation.
    const DriverEnvironment environment(eglDriver.value_or(GlDriver::Default));
    glfwApi().SetErrorCallback(recordGlfwError);
    if (!environmentSet("DISPLAY") && !environmentSet("WAYLAND_DISPLAY"))
        throw Error("view: no display (DISPLAY is not set), so no window can open; "
                    "`shadelab render` draws the same images without one");
    if (!glfwApi().Init())
        throw Error("view: cannot open the display ({}); `shadelab render` draws the same "
                    "images without one",
                    lastGlfwError);
    // The window system's own API (GLX on X11) first, then EGL: both work on Mesa under Xvfb,
    // but Mesa's EGL/X11 software path presents a frame several times slower (measured: the
    // built-in sphere at 800x600, 4.3 ms a frame through GLX against 19 ms through EGL).
    // SHADELAB_VIEW_CONTEXT=egl or =glx asks for one only.
    const char* forcedApi = std::getenv("SHADELAB_VIEW_CONTEXT");
    const std::string forced = eglDriver ? "egl" : forcedApi ? forcedApi : "";
    if (forced != "egl") {
        window_ = createWindow(title, width, height, GLFW_NATIVE_CONTEXT_API);
        backendName_ = "glfw-glx";
    }
    if (!window_ && forced != "glx") {
        window_ = createWindow(title, width, height, GLFW_EGL_CONTEXT_API);
        backendName_ = "glfw-egl";
    }
    if (!window_) {
        const std::string reason = lastGlfwError;
        glfwApi().Terminate();
        throw Error("view: cannot create a window with an OpenGL ES 3.0 context ({})", reason);
    }
    glfwApi().MakeContextCurrent(window_);
    try {
        gl_.load(
            [](const char* name) {
                return reinterpret_cast<void*>(glfwApi().GetProcAddress(name));
            },
            "view");
        if (eglDriver && *eglDriver != GlDriver::Default) {
            const GLubyte* renderer = gl_.GetString(GL_RENDERER);
            const std::string name = renderer ? reinterpret_cast<const char*>(renderer) : "?";
            if (!rendererIs(*eglDriver, name))
                throw Error("view --backend egl:{}: Mesa gave '{}' (this Mesa has no {})",
                            toString(*eglDriver), name, toString(*eglDriver));
        }
    } catch (...) {
        glfwApi().DestroyWindow(window_);
        glfwApi().Terminate();
        throw;
    }
}

GlfwWindow::~GlfwWindow() {
    glfwApi().DestroyWindow(window_);
    glfwApi().Terminate();
}

void GlfwWindow::setTitle(const std::string& title) {
    glfwApi().SetWindowTitle(window_, title.c_str());
}
void GlfwWindow::setSwapInterval(int interval) { glfwApi().SwapInterval(interval); }
void GlfwWindow::swapBuffers() { glfwApi().SwapBuffers(window_); }
void GlfwWindow::framebufferSize(int& width, int& height) const {
    glfwApi().GetFramebufferSize(window_, &width, &height);
}
bool GlfwWindow::closeRequested() const { return glfwApi().WindowShouldClose(window_) != 0; }

void GlfwWindow::makeCurrent() const { glfwApi().MakeContextCurrent(window_); }

// From the headers shadelab was built with: asking the library would load it, and X11 with it,
// for `info` (Debian's libglfw3-dev is the version of libglfw3 it depends on).
const char* glfwVersionText() {
#define SHADELAB_STRINGIFY(x) #x
#define SHADELAB_VERSION_TEXT(a, b, c)                                                             \
    SHADELAB_STRINGIFY(a) "." SHADELAB_STRINGIFY(b) "." SHADELAB_STRINGIFY(c)
    return SHADELAB_VERSION_TEXT(GLFW_VERSION_MAJOR, GLFW_VERSION_MINOR, GLFW_VERSION_REVISION);
#undef SHADELAB_VERSION_TEXT
#undef SHADELAB_STRINGIFY
}

} // namespace shadelab::gpu
