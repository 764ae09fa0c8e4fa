#include "gpu/platform/glfw_api.h"

#include "core/dynamic_library.h"

namespace shadelab::gpu {

const GlfwApi& glfwApi() {
    static const GlfwApi api = [] {
        const DynamicLibrary library =
            DynamicLibrary::open(SHADELAB_GLFW_SONAME, "view", "libglfw3");
        GlfwApi loaded;
#define SHADELAB_GLFW_LOAD(name)                                                                   \
    loaded.name = library.function<decltype(loaded.name)>("glfw" #name);
        SHADELAB_GLFW_FUNCTIONS(SHADELAB_GLFW_LOAD)
#undef SHADELAB_GLFW_LOAD
        return loaded;
    }();
    return api;
}

} // namespace shadelab::gpu
