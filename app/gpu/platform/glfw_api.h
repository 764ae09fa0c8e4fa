#pragma once
// The GLFW functions shadelab calls, as a table of function pointers from libglfw opened on
// first use: GLFW links libX11 and libxcb, which only `view` needs, so no other command loads
// them (docs/DESIGN.md, "Start-up"). The same pattern as gpu/gl_api.h's GL table.
// No GL header from GLFW: shadelab has its own (GLES 3, through gpu/gl_api.h).
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

namespace shadelab::gpu {

#define SHADELAB_GLFW_FUNCTIONS(X)                                                                 \
    X(Init)                                                                                        \
    X(Terminate)                                                                                   \
    X(SetErrorCallback)                                                                            \
    X(DefaultWindowHints)                                                                          \
    X(WindowHint)                                                                                  \
    X(CreateWindow)                                                                                \
    X(DestroyWindow)                                                                               \
    X(MakeContextCurrent)                                                                          \
    X(GetProcAddress)                                                                              \
    X(SetWindowTitle)                                                                              \
    X(SwapInterval)                                                                                \
    X(SwapBuffers)                                                                                 \
    X(GetFramebufferSize)                                                                          \
    X(GetWindowSize)                                                                               \
    X(WindowShouldClose)                                                                           \
    X(SetWindowUserPointer)                                                                        \
    X(GetWindowUserPointer)                                                                        \
    X(SetKeyCallback)                                                                              \
    X(SetMouseButtonCallback)                                                                      \
    X(SetCursorPosCallback)                                                                        \
    X(SetScrollCallback)                                                                           \
    X(GetCursorPos)                                                                                \
    X(PollEvents)                                                                                  \
    X(WaitEventsTimeout)

struct GlfwApi {
#define SHADELAB_GLFW_MEMBER(name) decltype(&::glfw##name) name = nullptr;
    SHADELAB_GLFW_FUNCTIONS(SHADELAB_GLFW_MEMBER)
#undef SHADELAB_GLFW_MEMBER
};

// Opens libglfw once (thread-safe); throws Error "view: cannot load libglfw.so.3: ..." naming
// the package to install.
const GlfwApi& glfwApi();

} // namespace shadelab::gpu
