// Headless EGL: Mesa's surfaceless platform (no window system, no GPU needed: llvmpipe), or,
// where that is missing, the first EGL device. A GLES 3 context with no surface at all; the
// renderer draws into its own framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdlib>
#include <mutex>
#include <optional>
#include <string>

#include "core/error.h"
#include "gpu/platform/context.h"

namespace shadelab::gpu {
namespace {

const char* eglErrorName(EGLint error) {
    switch (error) {
    case EGL_NOT_INITIALIZED:
        return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
        return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
        return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
        return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
        return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
        return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
        return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
        return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
        return "EGL_BAD_PARAMETER";
    default:
        return "EGL error";
    }
}

[[noreturn]] void fail(const char* what) {
    throw Error("--backend egl: {} ({}); try --backend osmesa", what, eglErrorName(eglGetError()));
}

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

class EglContext final : public Context {
public:
    explicit EglContext(GlDriver driver) {
        const DriverEnvironment environment(driver); // read by eglInitialize
        const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
        const std::string extensions = clientExtensions ? clientExtensions : "";
        auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!getPlatformDisplay) fail("EGL has no eglGetPlatformDisplayEXT");
        if (extensions.find("EGL_MESA_platform_surfaceless") != std::string::npos)
            display_ =
                getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        EGLint major = 0, minor = 0;
        if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor)) {
            platform_ = "device";
            display_ = deviceDisplay(getPlatformDisplay);
            if (display_ == EGL_NO_DISPLAY || !eglInitialize(display_, &major, &minor))
                fail("cannot open a headless EGL display (surfaceless or device platform)");
        }
        if (!eglBindAPI(EGL_OPENGL_ES_API)) fail("cannot bind the OpenGL ES API");
        const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION,
                                            0, EGL_NONE};
        // No config and no surface: EGL_KHR_no_config_context + EGL_KHR_surfaceless_context.
        context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, contextAttributes);
        if (context_ == EGL_NO_CONTEXT) {
            const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_NONE};
            EGLConfig config = nullptr;
            EGLint count = 0;
            if (eglChooseConfig(display_, configAttributes, &config, 1, &count) && count > 0)
                context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, contextAttributes);
        }
        if (context_ == EGL_NO_CONTEXT) fail("cannot create an OpenGL ES 3 context");
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            fail("cannot make the context current without a surface");
        gl_.load([](const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); },
                 "--backend egl");
    }

    ~EglContext() override {
        if (display_ != EGL_NO_DISPLAY) {
            eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
            if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
            eglTerminate(display_);
        }
    }

    const char* backendName() const override { return "egl"; }

    void makeCurrent() const override {
        // EGL still counts its context as current after OSMesa took libglapi's slot and would
        // skip a plain eglMakeCurrent: release it first.
        if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT) ||
            !eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_))
            throw Error("--backend egl: cannot make the EGL context current again");
    }

private:
    Facts platformFacts() const override {
        const auto text = [this](EGLint name) {
            const char* s = eglQueryString(display_, name);
            std::string value = s ? s : "?";
            while (!value.empty() && value.back() == ' ')
                value.pop_back(); // Mesa ends EGL_CLIENT_APIS with one
            return value;
        };
        return {{"EGL_VENDOR", text(EGL_VENDOR)},
                {"EGL_VERSION", text(EGL_VERSION)},
                {"EGL_CLIENT_APIS", text(EGL_CLIENT_APIS)},
                {"EGL platform", platform_}};
    }

    static EGLDisplay deviceDisplay(PFNEGLGETPLATFORMDISPLAYEXTPROC getPlatformDisplay) {
        auto queryDevices =
            reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
        if (!queryDevices) return EGL_NO_DISPLAY;
        EGLDeviceEXT devices[8];
        EGLint count = 0;
        if (!queryDevices(8, devices, &count) || count == 0) return EGL_NO_DISPLAY;
        return getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
    }

    EGLDisplay display_ = EGL_NO_DISPLAY;
    EGLContext context_ = EGL_NO_CONTEXT;
    // EGL_MESA_platform_surfaceless, else EGL_EXT_platform_device
    const char* platform_ = "surfaceless";
};

} // namespace

std::unique_ptr<Context> createEglContext(GlDriver driver) {
    std::unique_ptr<Context> context;
    try {
        context = std::make_unique<EglContext>(driver);
    } catch (const Error&) {
        if (driver != GlDriver::Zink) throw;
        // zink runs on a Vulkan driver: lavapipe, Debian's mesa-vulkan-drivers.
        throw Error("--backend egl:zink: Mesa's zink cannot start: it needs a Vulkan driver "
                    "(Debian's mesa-vulkan-drivers: lavapipe)");
    }
    if (driver == GlDriver::Default) return context;
    // The driver asked for, or a refusal (the context goes first, its display terminated).
    const GLubyte* renderer = context->gl().GetString(GL_RENDERER);
    const std::string name = renderer ? reinterpret_cast<const char*>(renderer) : "?";
    if (!rendererIs(driver, name)) {
        context.reset();
        throw Error("--backend egl:{}: Mesa gave '{}' (another EGL context of this process holds "
                    "the display, or this Mesa has no {})",
                    toString(driver), name, toString(driver));
    }
    return context;
}

} // namespace shadelab::gpu
