#pragma once
// The viewer's window: a GLFW window with an OpenGL ES 3.0 context, made current on the calling
// thread, its GlApi loaded through glfwGetProcAddress. A Context like the headless ones, so
// gpu::Renderer draws into it unchanged (into the default framebuffer, with draw()).
#include <optional>
#include <string>

#include "gpu/platform/context.h"

struct GLFWwindow;

namespace shadelab::gpu {

class GlfwWindow final : public Context {
public:
    // Opens a window of width x height screen coordinates. Throws Error in one line when there
    // is no display (pointing to `shadelab render`) or no GLES 3 context can be had. With
    // `eglDriver` the context is EGL's (not GLX's) with that Mesa driver, checked against
    // GL_RENDERER as the headless contexts are (`view --backend egl:softpipe`).
    GlfwWindow(const std::string& title, int width, int height,
               std::optional<GlDriver> eglDriver = std::nullopt);
    ~GlfwWindow() override;
    GlfwWindow(const GlfwWindow&) = delete;
    GlfwWindow& operator=(const GlfwWindow&) = delete;

    // "glfw-egl" or "glfw-glx": which context creation API gave the context.
    const char* backendName() const override { return backendName_; }
    void makeCurrent() const override;
    GLFWwindow* handle() const { return window_; }

    void setTitle(const std::string& title);
    // 0 draws as fast as it can (for measuring); 1 waits for the display's refresh.
    void setSwapInterval(int interval);
    void swapBuffers();
    // The framebuffer's size in pixels (what the viewport and a screenshot use).
    void framebufferSize(int& width, int& height) const;
    bool closeRequested() const;

private:
    GLFWwindow* window_ = nullptr;
    const char* backendName_ = "glfw";
};

// The GLFW library's own version string ("3.3.8 X11 GLX EGL OSMesa ..."), without a window.
const char* glfwVersionText();

} // namespace shadelab::gpu
