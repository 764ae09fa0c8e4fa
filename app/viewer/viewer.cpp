#include "viewer/viewer.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <numeric>

#include <fmt/format.h>

#include "core/error.h"
#include "core/text.h"
#include "core/image_io.h"
#include "gpu/platform/glfw_api.h"
#include "gpu/platform/glfw_window.h"
#include "gpu/renderer.h"
#include "shading/frame.h"
#include "viewer/orbit_camera.h"
#include "viewer/wireframe.h"

namespace shadelab::viewer {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFramePeriodMs = 1000.0 / 60.0; // the interactive frame rate cap

double millisecondsBetween(Clock::time_point from, Clock::time_point to) {
    return std::chrono::duration<double, std::milli>(to - from).count();
}

bool hasTextures(const Scene& scene) {
    return std::any_of(scene.materials.begin(), scene.materials.end(),
                       [](const Material& m) { return m.baseColorTexture >= 0; });
}

// T's "texture off": the same scene with the base colour textures dropped, so the material
// model is untouched (k = baseColorFactor x COLOR_0) and neither Frame nor the CPU reference
// needs to know about the switch.
Scene withoutTextures(const Scene& scene) {
    Scene copy = scene;
    for (Material& material : copy.materials) material.baseColorTexture = -1;
    return copy;
}

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    return text;
}

class Viewer {
public:
    Viewer(const Scene& scene, const ViewerOptions& options)
        : scene_(scene), options_(options), initial_(options.settings), settings_(options.settings),
          window_(windowTitle(), options.settings.width, options.settings.height),
          renderer_(window_), wireframe_(window_.gl()) {
        renderer_.setScene(scene_);
        if (hasTextures(scene_)) {
            untexturedScene_ = std::make_unique<Scene>(withoutTextures(scene_));
            untexturedRenderer_ = std::make_unique<gpu::Renderer>(window_);
            untexturedRenderer_->setScene(*untexturedScene_);
        }
        gpu::glfwApi().SetWindowUserPointer(window_.handle(), this);
        gpu::glfwApi().SetKeyCallback(window_.handle(), onKey);
        gpu::glfwApi().SetMouseButtonCallback(window_.handle(), onMouseButton);
        gpu::glfwApi().SetCursorPosCallback(window_.handle(), onCursor);
        gpu::glfwApi().SetScrollCallback(window_.handle(), onScroll);
        gpu::glfwApi().GetCursorPos(window_.handle(), &cursorX_, &cursorY_);
    }

    int run();

private:
    static Viewer& of(GLFWwindow* window) {
        return *static_cast<Viewer*>(gpu::glfwApi().GetWindowUserPointer(window));
    }
    static void onKey(GLFWwindow* window, int key, int scancode, int action, int mods);
    static void onMouseButton(GLFWwindow* window, int button, int action, int mods);
    static void onCursor(GLFWwindow* window, double x, double y);
    static void onScroll(GLFWwindow* window, double xoffset, double yoffset);

    void apply(Action action);
    Frame frameFor(ShadingMode mode) const;
    void drawFrame(const Frame& frame);
    void prepare();
    void screenshot();
    void beginOrbit();
    std::string windowTitle(double fps = 0.0, double frameMs = 0.0) const;

    const Scene& scene_;
    const ViewerOptions& options_;
    const RenderSettings initial_;
    RenderSettings settings_;
    OrbitCamera orbit_;
    Frame lastFrame_;
    std::deque<Action> pending_; // key presses of this frame, applied in order
    bool textureOn_ = true, wireframeOn_ = false, quit_ = false;
    bool dragging_ = false, lightHeld_ = false;
    double cursorX_ = 0.0, cursorY_ = 0.0;
    int screenshots_ = 0;
    std::unique_ptr<Scene> untexturedScene_;
    // The window before everything that holds GL objects, so its context is destroyed last.
    gpu::GlfwWindow window_;
    gpu::Renderer renderer_;
    std::unique_ptr<gpu::Renderer> untexturedRenderer_;
    WireframeOverlay wireframe_;
};

void Viewer::onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
    Viewer& viewer = of(window);
    if (key == GLFW_KEY_L) {
        viewer.lightHeld_ = action != GLFW_RELEASE;
        return;
    }
    // Shininess follows key repeat; every other key acts once per press.
    const bool repeatable = key == GLFW_KEY_LEFT_BRACKET || key == GLFW_KEY_RIGHT_BRACKET;
    if (action == GLFW_PRESS || (action == GLFW_REPEAT && repeatable))
        if (const auto mapped = actionForGlfwKey(key)) viewer.pending_.push_back(*mapped);
}

void Viewer::onMouseButton(GLFWwindow* window, int button, int action, int /*mods*/) {
    Viewer& viewer = of(window);
    // The cursor position is the one onCursor last saw, not a fresh query: by the time this
    // press is handled the pointer may have moved on, and the drag would lose that motion.
    if (button == GLFW_MOUSE_BUTTON_LEFT) viewer.dragging_ = action == GLFW_PRESS;
}

void Viewer::onCursor(GLFWwindow* window, double x, double y) {
    Viewer& viewer = of(window);
    const double dx = x - viewer.cursorX_, dy = y - viewer.cursorY_;
    viewer.cursorX_ = x;
    viewer.cursorY_ = y;
    int width = 0, height = 0;
    gpu::glfwApi().GetWindowSize(window, &width, &height);
    if (width <= 0 || height <= 0) return;
    if (viewer.lightHeld_) {
        // The light goes where the cursor is, in the plane of the eye, as far out as the
        // default light (which sits at (-0.6 d, 0.6 d, 0), d = the distance to the scene).
        const double d = glm::length(dvec3(viewer.lastFrame_.eyeFromWorld *
                                           dvec4(boundingSphere(viewer.scene_).center, 1.0)));
        const double nx = 2.0 * x / width - 1.0, ny = 1.0 - 2.0 * y / height;
        viewer.settings_.lightPositionEye = vec3(dvec3(nx * d, ny * d, 0.0));
    } else if (viewer.dragging_) {
        // A drag across the window's height turns the camera half a turn.
        const double radiansPerPixel = glm::pi<double>() / height;
        viewer.beginOrbit();
        viewer.orbit_.rotate(-dx * radiansPerPixel, dy * radiansPerPixel);
    }
}

void Viewer::onScroll(GLFWwindow* window, double /*xoffset*/, double yoffset) {
    Viewer& viewer = of(window);
    viewer.beginOrbit();
    viewer.orbit_.zoom(yoffset);
}

// The orbit takes over from whatever camera the last frame had (default framing, --eye, or a
// glTF camera), turning about --target or the scene's bounding-sphere centre.
void Viewer::beginOrbit() {
    if (orbit_.active()) return;
    const dvec3 eye = dvec3(glm::inverse(lastFrame_.eyeFromWorld)[3]);
    const dvec3 target = settings_.target.value_or(boundingSphere(scene_).center);
    orbit_.begin(eye, target, settings_.up);
}

void Viewer::apply(Action action) {
    switch (action) {
    case Action::Flat: settings_.mode = ShadingMode::Flat; break;
    case Action::Gouraud: settings_.mode = ShadingMode::Gouraud; break;
    case Action::Phong: settings_.mode = ShadingMode::Phong; break;
    case Action::CycleNormals:
        settings_.normals = settings_.normals == NormalSource::File       ? NormalSource::Averaged
                            : settings_.normals == NormalSource::Averaged ? NormalSource::Face
                                                                          : NormalSource::File;
        break;
    case Action::ToggleTexture:
        if (!untexturedRenderer_) std::cout << "T: this scene has no textures" << std::endl;
        textureOn_ = !textureOn_;
        break;
    case Action::ToggleInterpolation:
        settings_.interpolation = settings_.interpolation == Interpolation::Perspective
                                      ? Interpolation::Screen
                                      : Interpolation::Perspective;
        break;
    case Action::ToggleWireframe: wireframeOn_ = !wireframeOn_; break;
    case Action::ShininessDown: settings_.shininess = std::max(settings_.shininess / 2.0f, 1.0f); break;
    case Action::ShininessUp:
        settings_.shininess = std::min(std::max(settings_.shininess * 2.0f, 1.0f), 4096.0f);
        break;
    case Action::ResetCamera:
        orbit_.reset();
        settings_.lightPositionEye = initial_.lightPositionEye;
        break;
    case Action::Screenshot: screenshot(); break;
    case Action::Help: std::cout << keysHelp() << std::flush; break;
    case Action::Quit: quit_ = true; break;
    }
}

Frame Viewer::frameFor(ShadingMode mode) const {
    RenderSettings settings = settings_;
    settings.mode = mode;
    window_.framebufferSize(settings.width, settings.height);
    if (orbit_.active()) {
        settings.camera.reset();
        settings.eye = orbit_.eye();
        settings.target = orbit_.target();
    }
    return resolveFrame(scene_, settings);
}

void Viewer::drawFrame(const Frame& frame) {
    const gpu::GlApi& gl = window_.gl();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    const bool untextured = !textureOn_ && untexturedRenderer_;
    (untextured ? *untexturedRenderer_ : renderer_).draw(frame);
    if (wireframeOn_) wireframe_.draw(scene_, frame);
}

// Compiles every mode's program (and uploads its vertex layout) before the first frame, so
// switching modes never waits for the shader compiler.
void Viewer::prepare() {
    for (ShadingMode mode : kAllShadingModes) {
        const Frame frame = frameFor(mode);
        renderer_.draw(frame);
        if (untexturedRenderer_) untexturedRenderer_->draw(frame);
    }
}

// The framebuffer as the next swap would show it: drawn now, read back from the back buffer.
void Viewer::screenshot() {
    const Frame frame = frameFor(settings_.mode);
    drawFrame(frame);
    const Image image = gpu::readFramebuffer(window_.gl(), frame.width, frame.height,
                                             "reading back the window's framebuffer");
    const std::string path = replaceAll(replaceAll(options_.screenshotPattern, "{n}",
                                                   std::to_string(++screenshots_)),
                                        "{mode}", toString(frame.mode));
    try {
        writePng(path, image);
        std::cout << "screenshot: " << path << std::endl;
    } catch (const Error& e) {
        // A failed screenshot is reported; the window stays open.
        std::cerr << "shadelab: " << printable(e.what()) << std::endl;
    }
}

std::string Viewer::windowTitle(double fps, double frameMs) const {
    std::string title = fmt::format("shadelab view | {} | shininess {:g} | {} triangles",
                                    toString(settings_.mode), settings_.shininess,
                                    scene_.triangleCount());
    if (settings_.normals != NormalSource::File)
        title += fmt::format(" | {} normals", toString(settings_.normals));
    if (!textureOn_) title += " | texture off";
    if (settings_.interpolation == Interpolation::Screen) title += " | screen-space";
    if (wireframeOn_) title += " | wireframe";
    // The frame rate shown, and what a frame costs to draw and present (capped at 60 fps, the
    // cost tells how fast it could go).
    if (fps > 0.0) title += fmt::format(" | {:.1f} fps {:.1f} ms", fps, frameMs);
    return title;
}

int Viewer::run() {
    // --frames measures how fast frames can be drawn; a person gets the display's rate.
    window_.setSwapInterval(options_.frames ? 0 : 1);
    prepare();
    lastFrame_ = frameFor(settings_.mode);

    std::vector<double> frameTimesMs;
    std::size_t scripted = 0;
    Clock::time_point previous = Clock::now(), titleSince = previous;
    int titleFrames = 0;
    double titleWorkMs = 0.0; // drawing and presenting, without the wait for the next frame
    while (!quit_ && !window_.closeRequested()) {
        gpu::glfwApi().PollEvents();
        if (scripted < options_.scriptedKeys.size()) pending_.push_back(options_.scriptedKeys[scripted++]);
        while (!pending_.empty() && !quit_) {
            const Action action = pending_.front();
            pending_.pop_front();
            apply(action);
        }
        if (quit_) break;
        int width = 0, height = 0;
        window_.framebufferSize(width, height);
        if (width <= 0 || height <= 0) { // minimised: nothing to draw
            gpu::glfwApi().WaitEventsTimeout(0.1);
            continue;
        }
        const Clock::time_point drawStart = Clock::now();
        lastFrame_ = frameFor(settings_.mode);
        drawFrame(lastFrame_);
        window_.swapBuffers();

        const Clock::time_point now = Clock::now();
        frameTimesMs.push_back(millisecondsBetween(previous, now));
        previous = now;
        ++titleFrames;
        titleWorkMs += millisecondsBetween(drawStart, now);
        if (const double since = millisecondsBetween(titleSince, now); since >= 500.0) {
            window_.setTitle(windowTitle(1000.0 * titleFrames / since, titleWorkMs / titleFrames));
            titleSince = now;
            titleFrames = 0;
            titleWorkMs = 0.0;
        }
        if (options_.frames) {
            if (frameTimesMs.size() >= static_cast<std::size_t>(*options_.frames)) break;
        } else {
            // A person needs no more than 60 frames a second, and Xvfb and many software
            // setups ignore the swap interval: wait out the rest of the frame for input instead
            // of spinning, so the viewer leaves the CPU to everything else.
            const double spareSeconds = (kFramePeriodMs - millisecondsBetween(drawStart, now)) / 1000.0;
            if (spareSeconds > 0.0) gpu::glfwApi().WaitEventsTimeout(spareSeconds);
        }
    }

    if (options_.frames && !frameTimesMs.empty()) {
        std::vector<double> sorted = frameTimesMs;
        std::sort(sorted.begin(), sorted.end());
        const std::size_t n = sorted.size();
        const double median = n % 2 ? sorted[n / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0;
        const double mean = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(n);
        std::cout << fmt::format("{} frames at {}x{} ({}, {}): frame time mean {:.2f} ms, median "
                                 "{:.2f} ms ({:.1f} fps by the median)\n",
                                 n, lastFrame_.width, lastFrame_.height, toString(settings_.mode),
                                 window_.backendName(), mean, median, 1000.0 / median);
    }
    return 0;
}

} // namespace

int runViewer(const Scene& scene, const ViewerOptions& options) {
    Viewer viewer(scene, options);
    return viewer.run();
}

} // namespace shadelab::viewer
