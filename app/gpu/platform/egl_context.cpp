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
#include "gpu/platform/driver_environment.h"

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

struct NoDisplayLeft : Error {
    using Error::Error;
};

// The process's headless EGL displays. Mesa keeps one display per platform and native display
// and reads its driver when it is initialised, so each display has one driver: contexts of that
// driver share it, and it is terminated when the last of them goes. Two displays exist
// (surfaceless and the device platform's software device), so two drivers at most live in one
// process at once; a third is refused in one line (render::GpuContexts::makeRoomFor closes the
// least recently used one first where a command can: a suite worker; the bench refuses a third).
class Displays {
public:
    struct Slot {
        EGLDisplay display = EGL_NO_DISPLAY;
        const char* platform = "";
        GlDriver driver = GlDriver::Default;
        int users = 0;
    };

    static Displays& instance() {
        static Displays displays;
        return displays;
    }

    Slot& acquire(GlDriver driver) {
        const std::lock_guard lock(mutex_);
        for (Slot& slot : slots_)
            if (slot.users > 0 && slot.driver == driver) {
                ++slot.users;
                return slot;
            }
        for (Slot& slot : slots_)
            if (slot.users == 0 && initialise(slot, driver)) return slot;
        if (slots_[0].users > 0 && slots_[1].users > 0)
            throw NoDisplayLeft(
                "--backend egl{}{}: this process already holds EGL displays for {} and {}; "
                "Mesa sets a display's driver once, so a third needs another process",
                driver == GlDriver::Default ? "" : ":", toString(driver), nameOf(slots_[0].driver),
                nameOf(slots_[1].driver));
        fail("cannot open a headless EGL display (surfaceless or device platform)");
    }

    void release(Slot& slot) {
        const std::lock_guard lock(mutex_);
        if (--slot.users == 0) {
            eglTerminate(slot.display);
            slot.display = EGL_NO_DISPLAY;
        }
    }

private:
    Displays() {
        slots_[0].platform = "surfaceless";
        slots_[1].platform = "device";
    }
    static const char* nameOf(GlDriver driver) {
        return driver == GlDriver::Default ? "the default driver" : toString(driver);
    }

    // Opens the slot's display with `driver`'s environment around eglInitialize (which reads
    // it); false where the platform is missing or will not start.
    static bool initialise(Slot& slot, GlDriver driver) {
        const DriverEnvironment environment(driver);
        auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
            eglGetProcAddress("eglGetPlatformDisplayEXT"));
        if (!getPlatformDisplay) fail("EGL has no eglGetPlatformDisplayEXT");
        EGLDisplay display = EGL_NO_DISPLAY;
        if (std::string_view(slot.platform) == "surfaceless") {
            const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
            const std::string extensions = clientExtensions ? clientExtensions : "";
            if (extensions.find("EGL_MESA_platform_surfaceless") != std::string::npos)
                display =
                    getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
        } else {
            display = deviceDisplay(getPlatformDisplay);
        }
        EGLint major = 0, minor = 0;
        if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) return false;
        slot.display = display;
        slot.driver = driver;
        slot.users = 1;
        return true;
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

    std::mutex mutex_;
    Slot slots_[2];
};

class EglContext final : public Context {
public:
    explicit EglContext(GlDriver driver)
        : slot_(Displays::instance().acquire(driver)), display_(slot_.display) {
        try {
            start();
        } catch (...) {
            Displays::instance().release(slot_);
            throw;
        }
    }

    ~EglContext() override {
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (context_ != EGL_NO_CONTEXT) eglDestroyContext(display_, context_);
        Displays::instance().release(slot_);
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
    void start() {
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
                {"EGL platform", slot_.platform}};
    }

    Displays::Slot& slot_;
    EGLDisplay display_;
    EGLContext context_ = EGL_NO_CONTEXT;
};

} // namespace

std::unique_ptr<Context> createEglContext(GlDriver driver) {
    std::unique_ptr<Context> context;
    try {
        context = std::make_unique<EglContext>(driver);
    } catch (const NoDisplayLeft&) {
        throw;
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
        throw Error("--backend egl:{}: Mesa gave '{}' (this Mesa has no {}, or the environment "
                    "overrides it: MESA_LOADER_DRIVER_OVERRIDE)",
                    toString(driver), name, toString(driver));
    }
    return context;
}

} // namespace shadelab::gpu
