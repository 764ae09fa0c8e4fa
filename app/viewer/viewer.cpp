#include "viewer/viewer.h"

#include "choice/cost_file.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <deque>
#include <iostream>
#include <memory>
#include <numeric>

#include <fmt/format.h>

#include "choice/cost_model.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/image_io.h"
#include "core/statistics.h"
#include "core/text.h"
#include "gpu/platform/glfw_api.h"
#include "gpu/platform/glfw_window.h"
#include "gpu/renderer.h"
#include "ref/color_output.h"
#include "scene/procedural_scene.h"
#include "shading/frame.h"
#include "viewer/auto_chooser.h"
#include "viewer/error_view.h"
#include "viewer/orbit_camera.h"
#include "viewer/overlay.h"
#include "viewer/panes.h"
#include "viewer/wireframe.h"

namespace shadelab::viewer {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kFramePeriodMs = 1000.0 / 60.0;               // the interactive frame rate cap
constexpr double kOrbitStepRadians = glm::pi<double>() / 36.0; // an arrow key's turn: 5 degrees
// A key that changes what auto is asked (A, the budget, N, T, the shininess) waits this long
// for the new choice, so the frame after the key shows it (the built-in sphere's takes 20 to
// 60 ms); a longer prediction is drawn when it is ready, Phong or the last choice meanwhile.
// The camera, the light and the size never wait.
constexpr std::chrono::milliseconds kKeyWaitsForChoice{250};
// While the camera, the light or the size keep changing, the chooser is kept to a fifth of the
// time: after a choice that took d ms, the next moving question is asked no sooner than 4 d
// after it arrived; and at once when the question rests this long (the drag paused). On two
// cores that llvmpipe keeps busy drawing, a prediction running beside every frame slowed
// Phong's frames by a third to a half (torus:512 at 1920x1080), whatever its priority.
constexpr double kMotionDutyFactor = 4.0;
constexpr double kRestMs = 100.0;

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
    for (Material& material : copy.materials)
        material.baseColorTexture = -1;
    return copy;
}

class Viewer {
public:
    Viewer(const Scene& scene, const ViewerOptions& options)
        : scene_(&scene), options_(options), procedural_(options.procedural),
          panesOn_(!options.panes.empty()),
          paneModes_(options.panes.empty() ? std::vector<ShadingMode>(std::begin(kAllShadingModes),
                                                                      std::end(kAllShadingModes))
                                           : options.panes),
          paneAuto_(options.panes.empty() ? std::vector<bool>(paneModes_.size(), false)
                                          : options.autoPanes),
          initial_(options.settings), settings_(options.settings),
          window_(windowTitle(), options.settings.width, options.settings.height,
                  options.eglDriver),
          renderer_(window_), autoRenderer_(window_, renderer_),
          wireframe_(std::make_unique<WireframeOverlay>(window_.gl())), overlay_(window_.gl()),
          autoOn_(options.startInAuto), budget_(options.budget),
          keyChangedQuestion_(options.startInAuto) {
        useScene();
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
    bool applyModeKey(Action action);
    bool applyShadingKey(Action action);
    void applyExperimentKey(Action action);
    std::string lightTermsName() const;
    bool applyCameraKey(Action action);
    void applyWindowKey(Action action);
    void applyPendingKeys();
    // The frames counted for the title since `since`, and their drawing time.
    struct TitleRate {
        Clock::time_point since;
        int frames = 0;
        double workMs = 0.0; // drawing and presenting, without the wait for the next frame
    };
    void countForTitle(TitleRate& rate, Clock::time_point drawStart, Clock::time_point now);
    void waitOutFrame(Clock::time_point drawStart, Clock::time_point now);
    void reportFrameTimes(const std::vector<double>& frameTimesMs) const;
    Frame frameFor(ShadingMode mode) const;
    Frame frameFor(ShadingMode mode, int width, int height) const;
    void drawFrame(const Frame& frame);
    void useScene();
    void retessellate(bool finer);
    void togglePanes();
    void drawPanes(bool forScreenshot = false);
    std::string paneLabel(std::size_t pane) const;
    void cycleError();
    ErrorJob errorJob(const PaneLayout& layout, const std::vector<Frame>& frames);
    void updateError(const PaneLayout& layout, const std::vector<Frame>& frames, bool here);
    bool errorStale(const Frame& frame) const;
    void prepare();
    void screenshot();
    void beginOrbit();
    void switchToAuto();
    const Scene& shownScene() const {
        return !textureOn_ && untexturedScene_ ? *untexturedScene_ : *scene_;
    }
    // What draws shownScene(): T's untextured copy has a renderer of its own.
    gpu::Renderer& shownRenderer() {
        return !textureOn_ && untexturedRenderer_ ? *untexturedRenderer_ : renderer_;
    }
    // Auto: asks for the choice of `phongFrame` if it asks something new, and adopts a
    // finished choice (`waitForIt`: the choice of this very frame, waiting if need be).
    void updateAuto(const Frame& phongFrame, bool waitForIt);
    void adopt(AutoChoice choice);
    bool autoChoiceShown() const; // the current choice is for the shown scene and drawable
    std::string modeName() const;
    std::string windowTitle(double fps = 0.0, double frameMs = 0.0) const;
    void refreshTitle() { window_.setTitle(windowTitle(titleFps_, titleFrameMs_)); }

    const Scene* scene_;                // what is drawn: the caller's, or ownedScene_
    std::unique_ptr<Scene> ownedScene_; // the scene < and > made at another tessellation
    const ViewerOptions& options_;
    std::string procedural_; // the shown scene's --procedural spec ("": a file or the built-in)
    // V, --panes: whether the window is split, and each pane's mode (before window_: its title
    // names them).
    bool panesOn_;
    std::vector<ShadingMode> paneModes_;
    std::vector<bool> paneAuto_; // the auto pane: the cheapest drawing within E of Phong
    bool autoDrawn() const {     // auto draws the window, or a pane of it
        return autoOn_ ||
               (panesOn_ && std::find(paneAuto_.begin(), paneAuto_.end(), true) != paneAuto_.end());
    }
    void drawChoiceAt(const Frame& frame, int x, int y);
    const RenderSettings initial_;
    RenderSettings settings_;
    OrbitCamera orbit_;
    Frame lastFrame_;
    std::deque<Action> pending_; // key presses of this frame, applied in order
    bool textureOn_ = true, wireframeOn_ = false, quit_ = false;
    bool dragging_ = false, lightHeld_ = false;
    double cursorX_ = 0.0, cursorY_ = 0.0;
    int screenshots_ = 0;
    double titleFps_ = 0.0, titleFrameMs_ = 0.0; // the last measured, for a title set between
    std::unique_ptr<Scene> untexturedScene_;
    // The window before everything that holds GL objects, so its context is destroyed last.
    gpu::GlfwWindow window_;
    gpu::Renderer renderer_;
    std::unique_ptr<gpu::Renderer> untexturedRenderer_;
    gpu::Renderer autoRenderer_; // the scene of the current auto choice, when it cuts a primitive
    std::unique_ptr<WireframeOverlay> wireframe_; // made again for another scene
    Overlay overlay_;
    std::unique_ptr<WireframeOverlay>
        autoWireframe_; // the current auto scene's edges (W shows the cut)

    // --mode auto (A): the chooser's thread is started by the first switch to auto.
    bool autoOn_ = false;
    int budget_ = 2;
    std::unique_ptr<AutoChooser> chooser_;
    std::optional<AutoChoice> autoChoice_; // the choice drawn
    std::uint64_t requested_ = 0;          // the newest request's number (0: none)
    Frame requestedFrame_;                 // what it asked
    const Scene* requestedScene_ = nullptr;
    int requestedBudget_ = -1;
    std::string lastAutoError_;
    bool keyChangedQuestion_ =
        false;          // a key changed what auto is asked: the next frame waits a little
    Frame movingFrame_; // the question of the last frame, and since when it stands
    Clock::time_point movingSince_{};
    Clock::time_point answeredAt_{}; // when the current choice arrived
    bool autoCurrent_ = false;       // the choice drawn answers this frame's question
    bool adopted_ = false;

    // What each pane's drawing took since its label's last refresh, and at it (the figure).
    std::vector<double> paneWorkMs_, paneShownMs_;
    int panesTimed_ = 0; // frames of panes since the labels' last refresh

    // E: the panes' error (error_view.h): against what (none: off), the worker, the newest heat
    // maps and the camera and scene they are of, the job under way, and results to drop (made
    // against another reference).
    std::optional<ErrorReference> errorReference_;
    std::unique_ptr<ErrorWorker> errorWorker_;
    std::optional<ErrorResult> errorShown_;
    Frame errorFrame_, errorAskedFrame_;
    const Scene *errorScene_ = nullptr, *errorAskedScene_ = nullptr;
    std::uint64_t errorJobs_ = 0, errorDropBelow_ = 0;
    std::vector<double> errorTimesMs_; // of the heat maps the worker made, for --frames
};

void Viewer::onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int /*mods*/) {
    Viewer& viewer = of(window);
    if (key == GLFW_KEY_L) {
        viewer.lightHeld_ = action != GLFW_RELEASE;
        return;
    }
    // The steps (shininess, budget, orbit, zoom) follow key repeat; every other key acts once per
    // press.
    if (const auto mapped = actionForGlfwKey(key))
        if (action == GLFW_PRESS || (action == GLFW_REPEAT && repeats(*mapped)))
            viewer.pending_.push_back(*mapped);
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
                                           dvec4(boundingSphere(*viewer.scene_).center, 1.0)));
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
    const dvec3 target = settings_.target.value_or(boundingSphere(*scene_).center);
    orbit_.begin(eye, target, settings_.up);
}

// Auto chooses against perspective-correct Phong at highp: where the window draws something
// else, A says why it stays and changes nothing.
void Viewer::switchToAuto() {
    if (panesOn_) {
        std::cout << "A: auto draws the whole window; press V first" << std::endl;
        return;
    }
    if (settings_.renormalizeNormal ||
        !(settings_.ambientTerm && settings_.diffuseTerm && settings_.specularTerm)) {
        std::cout << "A: auto chooses against the lecture's Phong; press U or C back first"
                  << std::endl;
        return;
    }
    if (settings_.interpolation == Interpolation::Screen) {
        std::cout << "A: auto chooses against perspective-correct Phong; press I first"
                  << std::endl;
        return;
    }
    if (settings_.precision == Precision::Mediump) {
        std::cout << "A: auto chooses against Phong at highp; start without --precision mediump"
                  << std::endl;
        return;
    }
    autoOn_ = true;
    settings_.mode = ShadingMode::Phong; // drawn until the first choice is ready
}

// The keys that change what auto is asked (the next frame waits a little for its answer).
bool changesAutoQuestion(Action action) {
    switch (action) {
    case Action::Auto:
    case Action::BudgetDown:
    case Action::BudgetUp:
    case Action::CycleNormals:
    case Action::ToggleTexture:
    case Action::ShininessDown:
    case Action::ShininessUp:
        return true;
    default:
        return false;
    }
}

void Viewer::apply(Action action) {
    if (changesAutoQuestion(action)) keyChangedQuestion_ = true;
    if (!applyModeKey(action) && !applyShadingKey(action) && !applyCameraKey(action))
        applyWindowKey(action);
}

// 1, 2, 3, A and the budget: what draws. False for another key.
bool Viewer::applyModeKey(Action action) {
    switch (action) {
    case Action::Flat:
        autoOn_ = false;
        settings_.mode = ShadingMode::Flat;
        return true;
    case Action::Gouraud:
        autoOn_ = false;
        settings_.mode = ShadingMode::Gouraud;
        return true;
    case Action::Phong:
        autoOn_ = false;
        settings_.mode = ShadingMode::Phong;
        return true;
    case Action::Auto:
        switchToAuto();
        return true;
    case Action::BudgetDown:
    case Action::BudgetUp:
        budget_ = std::clamp(budget_ + (action == Action::BudgetUp ? 1 : -1), 0, 255);
        if (!autoOn_)
            std::cout << "auto's budget: E = " << budget_ << " (A switches to auto)" << std::endl;
        return true;
    default:
        return false;
    }
}

// Normals, texture, interpolation, wireframe and shininess: how a mode draws. False for another
// key.
bool Viewer::applyShadingKey(Action action) {
    switch (action) {
    case Action::CycleNormals:
        settings_.normals = settings_.normals == NormalSource::File       ? NormalSource::Averaged
                            : settings_.normals == NormalSource::Averaged ? NormalSource::Face
                                                                          : NormalSource::File;
        return true;
    case Action::ToggleTexture:
        if (!untexturedRenderer_) std::cout << "T: this scene has no textures" << std::endl;
        textureOn_ = !textureOn_;
        return true;
    case Action::ToggleInterpolation:
        if (autoDrawn()) {
            std::cout << "I: auto chooses against perspective-correct Phong; press 1, 2 or 3 first"
                      << std::endl;
            return true;
        }
        settings_.interpolation = settings_.interpolation == Interpolation::Perspective
                                      ? Interpolation::Screen
                                      : Interpolation::Perspective;
        return true;
    case Action::ToggleWireframe:
        wireframeOn_ = !wireframeOn_;
        return true;
    case Action::ShininessDown:
        settings_.shininess = std::max(settings_.shininess / 2.0f, 1.0f);
        return true;
    case Action::ToggleRenormalize:
    case Action::CycleLightTerms:
        applyExperimentKey(action);
        return true;
    case Action::ShininessUp:
        settings_.shininess = std::min(std::max(settings_.shininess * 2.0f, 1.0f), 4096.0f);
        return true;
    default:
        return false;
    }
}

// U and C, the lecture's experiments: they change what Phong is, which auto measures against.
void Viewer::applyExperimentKey(Action action) {
    const char* key = action == Action::ToggleRenormalize ? "U" : "C";
    if (autoDrawn()) {
        std::cout << key << ": auto measures against the lecture's Phong; press 1, 2 or 3 first"
                  << std::endl;
        return;
    }
    if (action == Action::ToggleRenormalize) {
        settings_.renormalizeNormal = !settings_.renormalizeNormal;
        std::cout << "U: Phong's interpolated normal "
                  << (settings_.renormalizeNormal ? "renormalised" : "as it arrives (the lecture)")
                  << std::endl;
    } else {
        // all -> ambient -> diffuse -> specular -> all (another mix, from --light-terms: all)
        RenderSettings& t = settings_;
        const int now = t.ambientTerm && t.diffuseTerm && t.specularTerm     ? 0
                        : t.ambientTerm && !t.diffuseTerm && !t.specularTerm ? 1
                        : !t.ambientTerm && t.diffuseTerm && !t.specularTerm ? 2
                        : !t.ambientTerm && !t.diffuseTerm && t.specularTerm ? 3
                                                                             : 3;
        const int next = (now + 1) % 4;
        t.ambientTerm = next == 0 || next == 1;
        t.diffuseTerm = next == 0 || next == 2;
        t.specularTerm = next == 0 || next == 3;
        std::cout << "C: " << lightTermsName() << std::endl;
    }
    refreshTitle();
}

// "ambient only", "ambient + specular" (--light-terms), "every light term".
std::string Viewer::lightTermsName() const {
    const RenderSettings& t = settings_;
    if (t.ambientTerm && t.diffuseTerm && t.specularTerm) return "every light term";
    std::vector<std::string> on;
    if (t.ambientTerm) on.emplace_back("ambient");
    if (t.diffuseTerm) on.emplace_back("diffuse");
    if (t.specularTerm) on.emplace_back("specular");
    return on.size() == 1 ? on.front() + " only" : fmt::format("{}", fmt::join(on, " + "));
}

// The orbit, the zoom and the reset (of the camera and the light). False for another key.
bool Viewer::applyCameraKey(Action action) {
    switch (action) {
    case Action::OrbitLeft:
    case Action::OrbitRight:
    case Action::OrbitUp:
    case Action::OrbitDown:
        beginOrbit();
        orbit_.rotate(action == Action::OrbitLeft    ? kOrbitStepRadians
                      : action == Action::OrbitRight ? -kOrbitStepRadians
                                                     : 0.0,
                      action == Action::OrbitUp     ? -kOrbitStepRadians
                      : action == Action::OrbitDown ? kOrbitStepRadians
                                                    : 0.0);
        return true;
    case Action::ZoomIn:
    case Action::ZoomOut:
        beginOrbit();
        orbit_.zoom(action == Action::ZoomIn ? 1.0 : -1.0);
        return true;
    case Action::ResetCamera:
        orbit_.reset();
        settings_.lightPositionEye = initial_.lightPositionEye;
        return true;
    default:
        return false;
    }
}

// The panes, the tessellation, the screenshot, the help and quitting.
void Viewer::applyWindowKey(Action action) {
    switch (action) {
    case Action::TogglePanes:
        togglePanes();
        break;
    case Action::CycleError:
        cycleError();
        break;
    case Action::TessellationDown:
    case Action::TessellationUp:
        retessellate(action == Action::TessellationUp);
        break;
    case Action::Screenshot:
        screenshot();
        break;
    case Action::Help:
        std::cout << keysHelp() << std::flush;
        break;
    case Action::Quit:
        quit_ = true;
        break;
    default:
        break;
    }
}

Frame Viewer::frameFor(ShadingMode mode) const {
    int width = 0, height = 0;
    window_.framebufferSize(width, height);
    return frameFor(mode, width, height);
}

// A frame of `mode` from the window's camera at width x height: the whole window's, or a pane's
// (whose default framing is then render's at the pane's size).
Frame Viewer::frameFor(ShadingMode mode, int width, int height) const {
    RenderSettings settings = settings_;
    settings.mode = mode;
    settings.width = width;
    settings.height = height;
    if (orbit_.active()) {
        settings.camera.reset();
        settings.eye = orbit_.eye();
        settings.target = orbit_.target();
    }
    return resolveFrame(*scene_, settings);
}

void Viewer::drawFrame(const Frame& frame) {
    const gpu::GlApi& gl = window_.gl();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    gpu::Renderer& base = shownRenderer();
    if (autoOn_ && autoChoiceShown()) {
        // The newest choice, drawn from this frame's camera: while the camera moves it may be
        // the choice of a camera a prediction behind (docs/auto.md "In the viewer").
        Frame chosen = frame;
        chosen.instanceModes = autoChoice_->instanceModes;
        if (autoChoice_->scene) {
            autoRenderer_.draw(chosen);
            if (wireframeOn_) {
                if (!autoWireframe_) autoWireframe_ = std::make_unique<WireframeOverlay>(gl);
                autoWireframe_->draw(*autoChoice_->scene, chosen);
            }
            return;
        }
        base.draw(chosen);
    } else {
        base.draw(frame);
    }
    if (wireframeOn_) wireframe_->draw(*scene_, frame);
}

// The auto pane: the newest choice drawn at the pane (Phong until the first), as drawFrame draws
// it in the whole window.
void Viewer::drawChoiceAt(const Frame& frame, int x, int y) {
    gpu::Renderer& base = shownRenderer();
    if (!autoChoiceShown()) {
        base.drawAt(frame, x, y);
        if (wireframeOn_) wireframe_->draw(*scene_, frame);
        return;
    }
    Frame chosen = frame;
    chosen.instanceModes = autoChoice_->instanceModes;
    if (autoChoice_->scene) {
        autoRenderer_.drawAt(chosen, x, y);
        if (wireframeOn_) {
            if (!autoWireframe_) autoWireframe_ = std::make_unique<WireframeOverlay>(window_.gl());
            autoWireframe_->draw(*autoChoice_->scene, chosen);
        }
        return;
    }
    base.drawAt(chosen, x, y);
    if (wireframeOn_) wireframe_->draw(*scene_, chosen);
}

// The renderers, the untextured copy and the wireframe for *scene_: at the start, and when < or >
// made the scene again. Auto's chooser goes with the scene it was asked about (its thread may be
// reading it).
void Viewer::useScene() {
    chooser_.reset();
    errorWorker_.reset(); // the exact image may be reading the scene
    errorShown_.reset();
    autoChoice_.reset();
    requested_ = 0;
    requestedScene_ = nullptr;
    autoWireframe_.reset();
    renderer_.setScene(*scene_);
    untexturedRenderer_.reset();
    untexturedScene_.reset();
    if (hasTextures(*scene_)) {
        untexturedScene_ = std::make_unique<Scene>(withoutTextures(*scene_));
        untexturedRenderer_ = std::make_unique<gpu::Renderer>(window_, renderer_);
        untexturedRenderer_->setScene(*untexturedScene_);
    }
    wireframe_ = std::make_unique<WireframeOverlay>(window_.gl());
}

// < and >: a procedural scene again at half or twice its segments (both counts where the spec
// names two). Anything else says in one line why it stays, and the window goes on.
void Viewer::retessellate(bool finer) {
    const char* key = finer ? ">" : "<";
    if (procedural_.empty()) {
        std::cerr << "shadelab: view: " << key
                  << ": a model file (or the built-in sphere) has no tessellation to change; "
                     "--procedural sphere:N, torus:N, plane:N and teapot:N have"
                  << std::endl;
        return;
    }
    const ProceduralSpec spec = parseProceduralSpec(procedural_);
    if (spec.cube || autoDrawn()) {
        std::cerr << "shadelab: view: " << key << ": "
                  << (spec.cube ? "the cube has no tessellation to change (its faces are flat)"
                                : "auto chooses its own triangles; press 1, 2 or 3 first")
                  << std::endl;
        return;
    }
    ProceduralSpec next = spec;
    next.tessellation = finer ? spec.tessellation * 2 : spec.tessellation / 2;
    if (spec.secondary != 0) next.secondary = finer ? spec.secondary * 2 : spec.secondary / 2;
    std::unique_ptr<Scene> made;
    try {
        made = std::make_unique<Scene>(proceduralScene(parseProceduralSpec(toString(next))));
    } catch (const Error& e) {
        std::cerr << "shadelab: view: " << key << ": " << toString(spec) << " is the "
                  << (finer ? "finest" : "coarsest") << " it goes (" << printable(e.what()) << ")"
                  << std::endl;
        return;
    }
    // The old scene is dropped only once the renderers have the new one.
    ownedScene_.swap(made);
    scene_ = ownedScene_.get();
    useScene();
    procedural_ = toString(next);
    std::cout << key << ": " << procedural_ << ", " << scene_->triangleCount() << " triangles"
              << std::endl;
    refreshTitle();
}

// V: the panes on and off. Auto chooses for the whole window, one drawing at a time.
void Viewer::togglePanes() {
    if (autoOn_) {
        std::cerr << "shadelab: view: V: the panes show their own modes, not auto's choice; press "
                     "1, 2 or 3 first"
                  << std::endl;
        return;
    }
    panesOn_ = !panesOn_;
    refreshTitle();
}

// The panes: each its mode from this frame's camera at the pane's size, timed to its end; with E
// their heat maps over them; then the labels in their bands. `forScreenshot`: the heat maps of this
// very frame, made here.
void Viewer::drawPanes(bool forScreenshot) {
    const gpu::GlApi& gl = window_.gl();
    gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
    int width = 0, height = 0;
    window_.framebufferSize(width, height);
    gl.Viewport(0, 0, width, height);
    // Once for every pane, in their common background (the bands are drawn over).
    const vec4 background = settings_.background;
    gl.ClearColor(background.r, background.g, background.b, background.a);
    gl.ClearDepthf(1.0f);
    gl.DepthMask(GL_TRUE);
    gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    const PaneLayout layout = paneLayout(width, height, static_cast<int>(paneModes_.size()));
    paneWorkMs_.resize(paneModes_.size(), 0.0);
    paneShownMs_.resize(paneModes_.size(), 0.0);
    gpu::Renderer& base = shownRenderer();
    std::vector<Frame> frames;
    ++panesTimed_;
    for (std::size_t i = 0; i < layout.scenes.size(); ++i) {
        const Clock::time_point start = Clock::now();
        const WindowRect& rect = layout.scenes[i];
        frames.push_back(frameFor(paneModes_[i], rect.width, rect.height));
        if (paneAuto_[i]) {
            // The auto pane: the choice for this pane's Phong frame (S waits for this very one).
            updateAuto(frames.back(), forScreenshot);
            drawChoiceAt(frames.back(), rect.x, rect.y);
        } else {
            base.drawAt(frames.back(), rect.x, rect.y);
            if (wireframeOn_) wireframe_->draw(*scene_, frames.back());
        }
        // Each pane finished before the next (glFinish): its time for the label, and faster on
        // llvmpipe than three panes in one go (the cat's three at 1920x1080, one Xvfb, one
        // after the other: 17.3 ms a frame against 22.0).
        gl.Finish();
        paneWorkMs_[i] += millisecondsBetween(start, Clock::now());
    }
    if (!frames.empty()) lastFrame_ = frames.front(); // the orbit and the light start from it
    if (errorReference_ && !frames.empty()) {
        updateError(layout, frames, forScreenshot);
        gl.BindFramebuffer(GL_FRAMEBUFFER, 0); // an off-screen Phong may have bound its own
        if (errorShown_ && errorShown_->heatmaps.size() == layout.scenes.size())
            for (std::size_t i = 0; i < layout.scenes.size(); ++i)
                if (errorShown_->heatmaps[i].width() == layout.scenes[i].width &&
                    errorShown_->heatmaps[i].height() == layout.scenes[i].height)
                    overlay_.drawImage(i, errorShown_->heatmaps[i], errorShown_->number,
                                       layout.scenes[i]);
    }
    for (std::size_t i = 0; i < layout.labels.size(); ++i)
        overlay_.drawText(i, paneLabel(i), layout.labels[i], errorReference_.has_value());
}

// E: off -> against Phong -> against the exact image (procedural scenes) -> off. The panes come
// on with it.
void Viewer::cycleError() {
    if (autoOn_) {
        std::cerr << "shadelab: view: E: the error shows in the panes, and auto draws the whole "
                     "window; press 1, 2 or 3 first"
                  << std::endl;
        return;
    }
    if (!errorReference_) {
        errorReference_ = ErrorReference::Phong;
        panesOn_ = true;
    } else if (*errorReference_ == ErrorReference::Phong && procedural_.empty()) {
        std::cerr << "shadelab: view: E: the exact image is drawn only for --procedural scenes "
                     "(their true surfaces); the error is off"
                  << std::endl;
        errorReference_.reset();
    } else if (*errorReference_ == ErrorReference::Phong) {
        errorReference_ = ErrorReference::Exact;
    } else {
        errorReference_.reset();
    }
    errorShown_.reset();
    errorDropBelow_ = errorJobs_ + 1; // a job under way was made against the other reference
    refreshTitle();
}

// What the worker needs for this frame: every pane read back from the window, and the reference:
// the Phong pane's image (or Phong drawn off-screen at the panes' size), or the scene and camera
// for the exact image.
ErrorJob Viewer::errorJob(const PaneLayout& layout, const std::vector<Frame>& frames) {
    ErrorJob job;
    job.number = ++errorJobs_;
    job.reference = *errorReference_;
    job.background = ref::writeColor(frames.front().background);
    for (const WindowRect& rect : layout.scenes)
        job.panes.push_back(gpu::readFramebuffer(window_.gl(), rect.x, rect.y, rect.width,
                                                 rect.height, "reading back a pane"));
    std::size_t phong = paneModes_.size();
    for (std::size_t i = 0; i < paneModes_.size() && phong == paneModes_.size(); ++i)
        if (paneModes_[i] == ShadingMode::Phong && !paneAuto_[i]) phong = i;
    if (job.reference == ErrorReference::Exact) {
        job.scene = &shownScene();
        job.frame = frameFor(ShadingMode::Phong, layout.scenes[0].width, layout.scenes[0].height);
    } else if (phong < job.panes.size()) {
        job.phong = job.panes[phong];
    } else {
        gpu::Renderer& base = shownRenderer();
        job.phong = base.render(
            frameFor(ShadingMode::Phong, layout.scenes[0].width, layout.scenes[0].height));
    }
    return job;
}

// The newest finished heat maps taken; a new job when the worker is free and what is shown is of
// another camera, light or scene (or, for S, made here and now).
void Viewer::updateError(const PaneLayout& layout, const std::vector<Frame>& frames, bool here) {
    if (!errorWorker_) errorWorker_ = std::make_unique<ErrorWorker>();
    if (std::optional<ErrorResult> done = errorWorker_->take();
        done && done->number >= errorDropBelow_) {
        errorTimesMs_.push_back(done->madeInMs);
        errorShown_ = std::move(done);
        errorFrame_ = errorAskedFrame_;
        errorScene_ = errorAskedScene_;
    }
    const bool stale = errorStale(frames.front());
    if (here && stale) {
        errorShown_ = makeErrorMaps(errorJob(layout, frames));
        errorFrame_ = frames.front();
        errorScene_ = &shownScene();
    } else if (stale && !errorWorker_->busy()) {
        errorAskedFrame_ = frames.front();
        errorAskedScene_ = &shownScene();
        errorWorker_->submit(errorJob(layout, frames));
    }
    if (errorShown_ && !errorShown_->error.empty()) {
        std::cerr << "shadelab: view: E: " << printable(errorShown_->error) << "; the error is off"
                  << std::endl;
        errorReference_.reset();
        errorShown_.reset();
    }
}

// Whether the heat maps shown are of another scene, camera or light than `frame`'s (or there are
// none).
bool Viewer::errorStale(const Frame& frame) const {
    return !errorShown_ || errorScene_ != &shownScene() || !sameChoiceInputs(errorFrame_, frame);
}

// "Gouraud | 2,304 triangles | 1.8 ms": the pane's mode, what it draws, and its drawing time
// over the last half second.
std::string Viewer::paneLabel(std::size_t pane) const {
    const ShadingMode mode = paneModes_[pane];
    std::string name = paneAuto_[pane]                ? fmt::format("auto {}", budget_)
                       : mode == ShadingMode::Flat    ? "flat"
                       : mode == ShadingMode::Gouraud ? "Gouraud"
                                                      : "Phong";
    std::string triangles = withThousands(scene_->triangleCount());
    if (paneAuto_[pane]) {
        // "auto 2: 1 gouraud x5 + phong | 576 (the mesh's 224) triangles", "choosing" meanwhile.
        if (!autoChoiceShown()) {
            name += ": choosing (Phong meanwhile)";
        } else {
            name += ": " + autoChoice_->decision.mix() + (autoCurrent_ ? "" : " (choosing)");
            triangles =
                withThousands(autoChoice_->trianglesDrawn) + " (the mesh's " + triangles + ")";
        }
    }
    const std::string drawn =
        fmt::format("{} | {} triangles | {:.1f} ms", name, triangles, paneShownMs_[pane]);
    std::string experiments;
    if (settings_.renormalizeNormal) experiments += " | renormalised";
    if (!(settings_.ambientTerm && settings_.diffuseTerm && settings_.specularTerm))
        experiments += " | " + lightTermsName();
    if (!errorReference_) return drawn + experiments;
    // E: "Gouraud - Phong: max 12/255", and "stale" while the camera has moved on from it.
    if (!errorShown_ || pane >= errorShown_->maxError.size())
        return fmt::format("{} - {}: computing", name, toString(*errorReference_));
    return fmt::format("{} - {}: max {}/255{}{}", name, toString(*errorReference_),
                       errorShown_->maxError[pane], errorStale(lastFrame_) ? " | stale" : "",
                       experiments);
}

bool Viewer::autoChoiceShown() const {
    return autoChoice_ && autoChoice_->error.empty() && autoChoice_->source == &shownScene();
}

void Viewer::updateAuto(const Frame& phongFrame, bool waitForIt) {
    if (!chooser_)
        chooser_ = std::make_unique<AutoChooser>(
            choice::costModelFor(options_.costModel, window_.description()).model);
    // A finished choice first, so that the question below is put to the newest one.
    if (std::optional<AutoChoice> made = chooser_->take()) adopt(std::move(*made));
    const Scene& scene = shownScene();
    const bool asked = requested_ != 0 && requestedScene_ == &scene &&
                       requestedBudget_ == budget_ && sameChoiceInputs(requestedFrame_, phongFrame);
    // A choice that holds for every viewpoint (the largest meshes: Phong at any camera) is
    // not asked again while the camera or the light moves.
    const bool holds = autoChoice_ && autoChoice_->request == requested_ &&
                       autoChoice_->holdsFor(scene, phongFrame, budget_, chooser_->cost());
    const Clock::time_point now = Clock::now();
    if (requested_ == 0 || !sameChoiceInputs(movingFrame_, phongFrame)) {
        movingFrame_ = phongFrame;
        movingSince_ = now;
    }
    // What only moved (the camera, the light, the size) waits for a rest or for its share of
    // the time; the first question, a key's and S's are asked at once.
    const bool settingChanged = requestedScene_ != &scene || requestedBudget_ != budget_;
    const bool answered = autoChoice_ && autoChoice_->request == requested_;
    const bool rested = millisecondsBetween(movingSince_, now) >= kRestMs;
    const bool dutyAllows = answered && millisecondsBetween(answeredAt_, now) >=
                                            kMotionDutyFactor * autoChoice_->madeInMs;
    const bool askNow = requested_ == 0 || settingChanged || waitForIt || keyChangedQuestion_ ||
                        rested || dutyAllows;
    if (!asked && !holds && askNow) {
        requested_ = chooser_->request(scene, phongFrame, budget_);
        requestedFrame_ = phongFrame;
        requestedScene_ = &scene;
        requestedBudget_ = budget_;
    }
    const bool behind = !autoChoice_ || autoChoice_->request != requested_;
    if (waitForIt && behind) {
        adopt(chooser_->chooseNewestHere());
    } else if (keyChangedQuestion_ && behind) {
        if (std::optional<AutoChoice> made = chooser_->waitForNewest(kKeyWaitsForChoice))
            adopt(std::move(*made));
    }
    keyChangedQuestion_ = false;
    // holdsFor is the whole rule (a cut choice: its own frame; Phong by cost: the boxes).
    autoCurrent_ =
        autoChoice_ && autoChoice_->holdsFor(scene, phongFrame, budget_, chooser_->cost());
    if (adopted_) refreshTitle();
    adopted_ = false;
}

void Viewer::adopt(AutoChoice made) {
    if (!made.error.empty() && made.error != lastAutoError_)
        std::cerr << "shadelab: auto: " << printable(made.error) << "; drawing phong" << std::endl;
    lastAutoError_ = made.error;
    const bool newScene = made.scene && (!autoChoice_ || autoChoice_->scene != made.scene);
    autoChoice_ = std::move(made);
    answeredAt_ = Clock::now();
    adopted_ = true; // the title is set once updateAuto knows whether it answers this frame
    if (newScene) {
        autoRenderer_.setScene(*autoChoice_->scene);
        autoWireframe_.reset();
    }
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
// In auto, of the choice for this camera: it waits for the prediction if one is under way.
void Viewer::screenshot() {
    const Frame frame = frameFor(settings_.mode);
    if (panesOn_) {
        drawPanes(true); // the whole window, its panes (with E the heat maps of this frame)
    } else {
        if (autoOn_) updateAuto(frame, true);
        drawFrame(frame);
    }
    const Image image = gpu::readFramebuffer(window_.gl(), frame.width, frame.height,
                                             "reading back the window's framebuffer");
    const std::string path =
        replaceAll(replaceAll(options_.screenshotPattern, "{n}", std::to_string(++screenshots_)),
                   "{mode}", modeName());
    try {
        writePng(path, image);
        // In auto, what the screenshot drew: the choice and its triangles.
        std::string drawn;
        if (autoDrawn() && autoChoiceShown())
            drawn = fmt::format(" (auto {}: {}, {} of {} triangles drawn)", budget_,
                                autoChoice_->decision.mix(), autoChoice_->trianglesDrawn,
                                scene_->triangleCount());
        std::cout << "screenshot: " << path << drawn << std::endl;
    } catch (const Error& e) {
        // A failed screenshot is reported; the window stays open.
        std::cerr << "shadelab: " << printable(e.what()) << std::endl;
    }
}

std::string Viewer::modeName() const {
    return panesOn_ ? "panes" : autoOn_ ? "auto" : toString(settings_.mode);
}

std::string Viewer::windowTitle(double fps, double frameMs) const {
    std::string mode = toString(settings_.mode);
    std::string drawn;
    if (autoOn_) {
        // "auto 2: 1 gouraud x17 + phong", and "(choosing)" while the camera has moved on from it.
        if (!autoChoiceShown()) {
            mode = fmt::format("auto {}: choosing (phong meanwhile)", budget_);
        } else {
            mode = fmt::format("auto {}: {}", budget_, autoChoice_->decision.mix());
            if (!autoCurrent_) mode += " (choosing)";
            drawn = fmt::format(" ({} drawn)", autoChoice_->trianglesDrawn);
        }
    }
    if (panesOn_) {
        std::vector<std::string> names;
        for (std::size_t i = 0; i < paneModes_.size(); ++i)
            names.push_back(paneAuto_[i] ? "auto" : toString(paneModes_[i]));
        mode = fmt::format("panes {}", fmt::join(names, " | "));
    }
    std::string title = fmt::format("shadelab view | {} | shininess {:g} | {} triangles{}", mode,
                                    settings_.shininess, scene_->triangleCount(), drawn);
    if (settings_.normals != NormalSource::File)
        title += fmt::format(" | {} normals", toString(settings_.normals));
    if (!textureOn_) title += " | texture off";
    if (settings_.interpolation == Interpolation::Screen) title += " | screen-space";
    if (settings_.renormalizeNormal) title += " | renormalised";
    if (!(settings_.ambientTerm && settings_.diffuseTerm && settings_.specularTerm))
        title += " | " + lightTermsName();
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
    if (autoOn_) refreshTitle();

    std::vector<double> frameTimesMs;
    std::size_t scripted = 0;
    Clock::time_point previous = Clock::now();
    TitleRate rate{previous};
    while (!quit_ && !window_.closeRequested()) {
        gpu::glfwApi().PollEvents();
        if (scripted < options_.scriptedKeys.size())
            pending_.push_back(options_.scriptedKeys[scripted++]);
        applyPendingKeys();
        if (quit_) break;
        int width = 0, height = 0;
        window_.framebufferSize(width, height);
        if (width <= 0 || height <= 0) { // minimised: nothing to draw
            gpu::glfwApi().WaitEventsTimeout(0.1);
            continue;
        }
        const Clock::time_point drawStart = Clock::now();
        if (panesOn_) {
            drawPanes();
        } else {
            lastFrame_ = frameFor(settings_.mode);
            if (autoOn_) updateAuto(lastFrame_, false);
            drawFrame(lastFrame_);
        }
        window_.swapBuffers();

        const Clock::time_point now = Clock::now();
        frameTimesMs.push_back(millisecondsBetween(previous, now));
        previous = now;
        countForTitle(rate, drawStart, now);
        if (options_.frames) {
            if (frameTimesMs.size() >= static_cast<std::size_t>(*options_.frames)) break;
        } else {
            waitOutFrame(drawStart, now);
        }
    }

    if (options_.frames && !frameTimesMs.empty()) reportFrameTimes(frameTimesMs);
    return 0;
}

void Viewer::applyPendingKeys() {
    while (!pending_.empty() && !quit_) {
        const Action action = pending_.front();
        pending_.pop_front();
        apply(action);
    }
}

// The title's rate: every half second, the frames a second and what a frame cost to draw and
// present over that time.
void Viewer::countForTitle(TitleRate& rate, Clock::time_point drawStart, Clock::time_point now) {
    ++rate.frames;
    rate.workMs += millisecondsBetween(drawStart, now);
    if (const double since = millisecondsBetween(rate.since, now); since >= 500.0) {
        titleFps_ = 1000.0 * rate.frames / since;
        titleFrameMs_ = rate.workMs / rate.frames;
        for (std::size_t i = 0; i < paneWorkMs_.size() && panesTimed_ > 0; ++i) {
            paneShownMs_[i] = paneWorkMs_[i] / panesTimed_;
            paneWorkMs_[i] = 0.0;
        }
        panesTimed_ = 0;
        refreshTitle();
        rate = TitleRate{now};
    }
}

// A person needs no more than 60 frames a second, and Xvfb and many software setups ignore the
// swap interval: wait out the rest of the frame for input instead of spinning, so the viewer
// leaves the CPU to everything else.
void Viewer::waitOutFrame(Clock::time_point drawStart, Clock::time_point now) {
    const double spareSeconds = (kFramePeriodMs - millisecondsBetween(drawStart, now)) / 1000.0;
    if (spareSeconds > 0.0) gpu::glfwApi().WaitEventsTimeout(spareSeconds);
}

// --frames: the frame times' summary, the file of them (--frame-times), and what auto's chooser
// did meanwhile.
void Viewer::reportFrameTimes(const std::vector<double>& frameTimesMs) const {
    const std::size_t n = frameTimesMs.size();
    const double middle = median(frameTimesMs);
    int windowWidth = 0, windowHeight = 0;
    window_.framebufferSize(windowWidth, windowHeight);
    const double mean =
        std::accumulate(frameTimesMs.begin(), frameTimesMs.end(), 0.0) / static_cast<double>(n);
    // The first frame uploads the scene and starts everything: the worst is of the others.
    const double worst =
        n > 1 ? *std::max_element(frameTimesMs.begin() + 1, frameTimesMs.end()) : frameTimesMs[0];
    std::cout << fmt::format(
        "{} frames at {}x{} ({}, {}: {}): frame time mean {:.2f} ms, median "
        "{:.2f} ms, worst {:.2f} ms after the first ({:.2f} ms) ({:.1f} fps by the median); "
        "{} triangles{}\n",
        n, windowWidth, windowHeight, modeName(), window_.backendName(), window_.description(),
        mean, middle, worst, frameTimesMs[0], 1000.0 / middle, scene_->triangleCount(),
        panesOn_ ? fmt::format(" in each of {} panes", paneModes_.size()) : "");
    if (options_.frameTimesPath) {
        std::string lines;
        for (double ms : frameTimesMs)
            lines += fmt::format("{:.3f}\n", ms);
        writeFileAtomically(*options_.frameTimesPath, lines); // throws Error naming the file
    }
    if (!errorTimesMs_.empty())
        // What E's thread did meanwhile: how often the heat maps caught up with the camera.
        std::cout << fmt::format(
            "E: {} heat maps while drawing (median {:.2f} ms, worst {:.2f} ms)\n",
            errorTimesMs_.size(), median(errorTimesMs_),
            *std::max_element(errorTimesMs_.begin(), errorTimesMs_.end()));
    if (chooser_) {
        // What the chooser's thread did meanwhile: how many cameras it caught up with.
        const std::vector<double> predictions = chooser_->predictionTimesMs();
        std::cout << fmt::format(
            "auto {}: {} predictions while drawing (median {:.2f} ms, worst {:.2f} ms); "
            "last choice: {}\n",
            budget_, predictions.size(), median(predictions),
            predictions.empty() ? 0.0 : *std::max_element(predictions.begin(), predictions.end()),
            autoChoiceShown() ? autoChoice_->decision.mix() : std::string("none yet"));
    }
}

} // namespace

int runViewer(const Scene& scene, const ViewerOptions& options) {
    Viewer viewer(scene, options);
    return viewer.run();
}

} // namespace shadelab::viewer
