#pragma once
// The environment Mesa reads a driver from (GALLIUM_DRIVER; zink's loader override), set while
// a display is initialised and put back after: headless EGL contexts (egl_context.cpp) and the
// viewer's window (glfw_window.cpp) both ask for a driver this way.
#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gpu/platform/context.h"

namespace shadelab::gpu {

// The environment Mesa reads a display's driver from, set for one eglInitialize and put back
// (under a lock: the environment is the process's). zink takes a CPU Vulkan device (lavapipe)
// only where LIBGL_ALWAYS_SOFTWARE is set, and is loaded by the loader's override, not
// GALLIUM_DRIVER (which would load swrast_dri.so).
class DriverEnvironment {
public:
    explicit DriverEnvironment(GlDriver driver) {
        if (driver == GlDriver::Default) return;
        lock_.emplace(mutex());
        const bool zink = driver == GlDriver::Zink;
        set("GALLIUM_DRIVER", zink ? nullptr : toString(driver));
        set("MESA_LOADER_DRIVER_OVERRIDE", zink ? "zink" : nullptr);
        set("LIBGL_ALWAYS_SOFTWARE", zink ? "1" : nullptr);
        // lavapipe looks for a Wayland display, and libwayland prints "XDG_RUNTIME_DIR is
        // invalid" to stderr where it is unset: a path with no display keeps it quiet.
        if (zink && !std::getenv("XDG_RUNTIME_DIR")) set("XDG_RUNTIME_DIR", "/nonexistent");
    }
    ~DriverEnvironment() {
        for (const auto& [name, value] : saved_)
            if (value)
                setenv(name, value->c_str(), 1);
            else
                unsetenv(name);
    }
    DriverEnvironment(const DriverEnvironment&) = delete;
    DriverEnvironment& operator=(const DriverEnvironment&) = delete;

private:
    static std::mutex& mutex() {
        static std::mutex m;
        return m;
    }
    void set(const char* name, const char* value) {
        const char* old = std::getenv(name);
        saved_.emplace_back(name, old ? std::optional<std::string>(old) : std::nullopt);
        if (value)
            setenv(name, value, 1);
        else
            unsetenv(name);
    }
    std::optional<std::lock_guard<std::mutex>> lock_;
    std::vector<std::pair<const char*, std::optional<std::string>>> saved_;
};

} // namespace shadelab::gpu
