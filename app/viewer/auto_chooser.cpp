#include "viewer/auto_chooser.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "choice/simplified_bound.h"
#include "core/error.h"
#include "shading/drawing_choice.h"

namespace shadelab::viewer {
namespace {

bool sameLight(const LightEye& a, const LightEye& b) {
    return a.position == b.position && a.diffuse == b.diffuse && a.specular == b.specular &&
           a.spot == b.spot && a.spotDirection == b.spotDirection && a.spotScale == b.spotScale &&
           a.spotOffset == b.spotOffset;
}

// The chooser's thread below the window's: Linux keeps a nice value per thread. Nice +10
// weighs it a tenth of the window's threads, and never starves it as SCHED_IDLE would on a
// machine whose cores other programs keep busy (a CI runner).
void lowerThisThreadsPriority() {
    const auto tid = static_cast<id_t>(syscall(SYS_gettid));
    (void)setpriority(PRIO_PROCESS, tid, 10); // best effort: a refusal leaves it as it was
}

} // namespace

bool sameChoiceInputs(const Frame& a, const Frame& b, bool viewpoint) {
    if (a.width != b.width || a.height != b.height || a.normals != b.normals ||
        a.precision != b.precision || a.interpolation != b.interpolation ||
        a.ambient != b.ambient || a.shininess != b.shininess || a.background != b.background ||
        a.specularGuard != b.specularGuard || a.undefinedGuards != b.undefinedGuards ||
        a.renormalizeNormal != b.renormalizeNormal || a.ambientTerm != b.ambientTerm ||
        a.diffuseTerm != b.diffuseTerm || a.specularTerm != b.specularTerm ||
        a.floatDepth != b.floatDepth || a.lights.size() != b.lights.size())
        return false;
    if (!viewpoint) return true;
    if (a.eyeFromWorld != b.eyeFromWorld || a.clipFromEye != b.clipFromEye || a.znear != b.znear ||
        a.zfar != b.zfar)
        return false;
    for (std::size_t i = 0; i < a.lights.size(); ++i)
        if (!sameLight(a.lights[i], b.lights[i])) return false;
    return true;
}

bool AutoChoice::holdsFor(const Scene& askedScene, const Frame& phongFrame, int budgetAsked,
                          const choice::CostModel& cost) const {
    if (source != &askedScene || budget != budgetAsked || !error.empty()) return false;
    if (!phongByCost) return sameChoiceInputs(frame, phongFrame);
    if (!sameChoiceInputs(frame, phongFrame, false)) return false;
    if (budget == 0) return true;
    for (std::size_t i = 0; i < boxes.size(); ++i)
        if (choice::maySimplify(*source, i, phongFrame) ||
            !choice::phongCheapestUpTo(
                *source, source->meshes[source->instances[i].mesh], phongFrame, boxes[i],
                choice::boxPixels(boxes[i], source->instances[i], phongFrame), cost))
            return false;
    return true;
}

AutoChooser::AutoChooser(choice::CostModel cost)
    : cost_(std::move(cost)), thread_([this] { work(); }) {}

AutoChooser::~AutoChooser() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

std::uint64_t AutoChooser::request(const Scene& scene, const Frame& phongFrame, int budget) {
    std::lock_guard lock(mutex_);
    Request r;
    r.number = ++requested_;
    r.scene = &scene;
    r.frame = phongFrame;
    r.frame.mode = ShadingMode::Phong;
    r.frame.instanceModes.clear();
    r.budget = budget;
    newest_ = r;
    next_ = std::move(r);
    changed_.notify_all();
    return requested_;
}

std::optional<AutoChoice> AutoChooser::take() {
    std::lock_guard lock(mutex_);
    std::optional<AutoChoice> out = std::move(done_);
    done_.reset();
    return out;
}

AutoChoice AutoChooser::waitForNewest() {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return finished_ == requested_ && done_; });
    AutoChoice out = std::move(*done_);
    done_.reset();
    return out;
}

AutoChoice AutoChooser::chooseNewestHere() {
    std::unique_lock lock(mutex_);
    if (finished_ == requested_ && done_) {
        AutoChoice out = std::move(*done_);
        done_.reset();
        return out;
    }
    const Request request = newest_;
    if (next_ && next_->number == request.number)
        next_.reset(); // not started: the chooser need not
    lock.unlock();
    const auto start = std::chrono::steady_clock::now();
    AutoChoice made = choose(request);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    made.madeInMs = ms;
    lock.lock();
    if (request.number > finished_) {
        finished_ = request.number;
        timesMs_.push_back(ms);
    }
    // An answer of the chooser's thread to this request or an older one, whether it came before
    // this one (it may have taken the same request and finished first) or not: nobody takes it.
    if (done_ && done_->request <= request.number) done_.reset();
    return made;
}

std::optional<AutoChoice> AutoChooser::waitForNewest(std::chrono::milliseconds limit) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, limit, [this] { return finished_ == requested_ && done_; }))
        return std::nullopt;
    std::optional<AutoChoice> out = std::move(done_);
    done_.reset();
    return out;
}

std::vector<double> AutoChooser::predictionTimesMs() const {
    std::lock_guard lock(mutex_);
    return timesMs_;
}

AutoChoice AutoChooser::choose(const Request& request) const {
    AutoChoice out;
    out.request = request.number;
    out.source = request.scene;
    out.frame = request.frame;
    out.budget = request.budget;
    try {
        const auto start = std::chrono::steady_clock::now();
        choice::PredictOptions options;
        options.threads = 1;
        out.decision =
            choice::predictDrawings(*request.scene, request.frame, request.budget, cost_, options);
        out.decision.decideMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        const std::vector<DrawingChoice> choices = out.decision.choices();
        const bool cuts = std::any_of(choices.begin(), choices.end(),
                                      [](const DrawingChoice& c) { return !c.asGiven(); });
        Frame drawn = request.frame;
        if (cuts) {
            out.scene = std::make_shared<const Scene>(withChoices(*request.scene, drawn, choices));
        } else {
            drawn.instanceModes.clear();
            for (const DrawingChoice& c : choices)
                drawn.instanceModes.push_back(c.mode);
        }
        out.instanceModes = drawn.instanceModes;
        out.trianglesDrawn = (out.scene ? *out.scene : *request.scene).triangleCount();
        const Scene& scene = *request.scene;
        out.phongByCost = request.budget == 0;
        if (!out.phongByCost) {
            for (const Instance& instance : scene.instances)
                out.boxes.push_back(choice::modelBox(scene.meshes[instance.mesh]));
            out.phongByCost = true; // asked of the boxes: is every primitive Phong by cost here?
            out.phongByCost = out.holdsFor(scene, request.frame, request.budget, cost_);
            if (!out.phongByCost) out.boxes.clear();
        }
    } catch (const Error& e) {
        out.error = e.what();
    } catch (const std::bad_alloc&) {
        out.error = "out of memory while choosing";
    }
    return out;
}

void AutoChooser::work() {
    lowerThisThreadsPriority();
    std::unique_lock lock(mutex_);
    for (;;) {
        changed_.wait(lock, [this] { return stop_ || next_; });
        if (stop_) return;
        const Request request = std::move(*next_);
        next_.reset();
        lock.unlock();
        const auto start = std::chrono::steady_clock::now();
        AutoChoice made = choose(request);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        lock.lock();
        if (request.number <= finished_) continue; // made on the caller's thread meanwhile
        made.madeInMs = ms;
        timesMs_.push_back(ms);
        finished_ = request.number;
        done_ = std::move(made); // an older finished choice nobody took is replaced
        changed_.notify_all();
    }
}

} // namespace shadelab::viewer
