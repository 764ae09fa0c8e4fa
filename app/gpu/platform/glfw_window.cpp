#include "gpu/platform/glfw_window.h"

#include <cstdlib>
#include <string>

// No GL header from GLFW: shadelab has its own (GLES 3, through gpu/gl_api.h).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "core/error.h"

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
    glfwDefaultWindowHints();
    glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_ES_API);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 0);
    glfwWindowHint(GLFW_CONTEXT_CREATION_API, creationApi);
    // The same depth precision as the off-screen framebuffer of `render` (DEPTH_COMPONENT24).
    glfwWindowHint(GLFW_DEPTH_BITS, 24);
    glfwWindowHint(GLFW_RED_BITS, 8);
    glfwWindowHint(GLFW_GREEN_BITS, 8);
    glfwWindowHint(GLFW_BLUE_BITS, 8);
    glfwWindowHint(GLFW_SAMPLES, 0); // no multisampling: render's images have none
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    return glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
}

} // namespace

GlfwWindow::GlfwWindow(const std::string& title, int width, int height) {
    glfwSetErrorCallback(recordGlfwError);
    if (!environmentSet("DISPLAY") && !environmentSet("WAYLAND_DISPLAY"))
        throw Error("view: no display (DISPLAY is not set), so no window can open; "
                    "`shadelab render` draws the same images without one");
    if (!glfwInit())
        throw Error("view: cannot open the display ({}); `shadelab render` draws the same "
                    "images without one",
                    lastGlfwError);
    // The window system's own API (GLX on X11) first, then EGL: both work on Mesa under Xvfb,
    // but Mesa's EGL/X11 software path presents a frame several times slower (measured: the
    // built-in sphere at 800x600, 4.3 ms a frame through GLX against 19 ms through EGL).
    // SHADELAB_VIEW_CONTEXT=egl or =glx asks for one only.
    const char* forcedApi = std::getenv("SHADELAB_VIEW_CONTEXT");
    const std::string forced = forcedApi ? forcedApi : "";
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
        glfwTerminate();
        throw Error("view: cannot create a window with an OpenGL ES 3.0 context ({})", reason);
    }
    glfwMakeContextCurrent(window_);
    try {
        gl_.load([](const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); },
                 "view");
    } catch (...) {
        glfwDestroyWindow(window_);
        glfwTerminate();
        throw;
    }
}

GlfwWindow::~GlfwWindow() {
    glfwDestroyWindow(window_);
    glfwTerminate();
}

void GlfwWindow::setTitle(const std::string& title) { glfwSetWindowTitle(window_, title.c_str()); }
void GlfwWindow::setSwapInterval(int interval) { glfwSwapInterval(interval); }
void GlfwWindow::swapBuffers() { glfwSwapBuffers(window_); }
void GlfwWindow::framebufferSize(int& width, int& height) const {
    glfwGetFramebufferSize(window_, &width, &height);
}
bool GlfwWindow::closeRequested() const { return glfwWindowShouldClose(window_) != 0; }

void GlfwWindow::makeCurrent() const { glfwMakeContextCurrent(window_); }

const char* glfwVersionText() { return glfwGetVersionString(); }

} // namespace shadelab::gpu
