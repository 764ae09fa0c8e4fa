#pragma once
// The viewer's `--mode auto` (key A, docs/auto.md "In the viewer"): the prediction of
// choice/predict.h made again whenever what it depends on changes (the camera, the light, the
// window's size, the shininess, the normals, the texture, the budget), on a thread of its own,
// so that a frame never waits for it. The window draws the newest choice it has; until the
// first one is ready it draws Phong, which is within every budget.
//
// The thread runs at a lower priority than the window (nice +10, one thread for the bound): on
// a machine whose cores llvmpipe already uses for the frame, the frame goes first and the
// choice follows it. (Not SCHED_IDLE: on a machine busy with other work it would never run.)
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "choice/auto_choice.h"
#include "choice/cost_model.h"
#include "choice/predict.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::viewer {

// Whether two frames of the same scene ask the prediction the same question: everything but
// the mode (the camera, the size, the lights, the material settings, the guards); with
// `viewpoint` false, everything but the mode, the camera and the lights.
bool sameChoiceInputs(const Frame& a, const Frame& b, bool viewpoint = true);

struct AutoChoice {
    std::uint64_t request = 0;     // which request it answers (AutoChooser::request's number)
    const Scene* source = nullptr; // the scene it was chosen for
    Frame frame;                   // the frame it was chosen for (in Phong)
    choice::AutoDecision decision;
    // The scene that draws it, when some primitive is cut (withChoices); null: `source` itself,
    // each instance in its chosen mode.
    std::shared_ptr<const Scene> scene;
    std::vector<ShadingMode> instanceModes; // for the drawing scene's instances
    std::size_t trianglesDrawn = 0;
    std::string error;     // why no choice could be made (then the window draws Phong)
    double madeInMs = 0.0; // wall time the chooser took over it (prediction and cut)
    int budget = 0;
    // Every primitive Phong because no other drawing is cheaper at the pixels its box covers
    // (choice::phongCheapestUpTo), or E = 0: then for another camera or light the prediction
    // chooses the same wherever that still holds, which holdsFor checks from the boxes (eight
    // corners a primitive) instead of predicting again.
    bool phongByCost = false;
    std::vector<choice::ModelBox> boxes; // per instance of `source`, with phongByCost

    // Whether this choice is the prediction's for `scene` drawn as `phongFrame` within `budget`.
    bool holdsFor(const Scene& askedScene, const Frame& phongFrame, int budgetAsked,
                  const choice::CostModel& cost) const;
};

class AutoChooser {
public:
    explicit AutoChooser(choice::CostModel cost);
    ~AutoChooser(); // stops the thread; a prediction under way is finished and dropped
    AutoChooser(const AutoChooser&) = delete;
    AutoChooser& operator=(const AutoChooser&) = delete;

    // Asks for the choice of `scene` (which must outlive the chooser's use of it) drawn as
    // `phongFrame` within `budget` steps. A request not yet started is replaced: during a drag
    // only the newest camera is worked on. Returns the request's number.
    std::uint64_t request(const Scene& scene, const Frame& phongFrame, int budget);

    // The newest finished choice not taken yet, if any.
    std::optional<AutoChoice> take();
    // Blocks until the choice of the newest request is finished and returns it.
    AutoChoice waitForNewest();
    // The choice of the newest request, made on the calling thread (at its priority, not the
    // chooser's) unless it is finished already: S, whose screenshot shows the choice for its
    // own camera, never one a step behind. The chooser's own answer to it is then dropped.
    AutoChoice chooseNewestHere();
    // The same for at most `limit`; nothing if the choice is not ready by then.
    std::optional<AutoChoice> waitForNewest(std::chrono::milliseconds limit);

    // How many predictions finished, and how long they took (wall time, ms), since the start.
    std::vector<double> predictionTimesMs() const;
    const choice::CostModel& cost() const { return cost_; }

private:
    struct Request {
        std::uint64_t number = 0;
        const Scene* scene = nullptr;
        Frame frame;
        int budget = 0;
    };
    void work();
    AutoChoice choose(const Request& request) const;

    const choice::CostModel cost_;
    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::optional<Request> next_;    // waiting to be started
    Request newest_;                 // the newest request (waiting, under way or done)
    std::optional<AutoChoice> done_; // finished, not taken
    std::uint64_t requested_ = 0;    // the newest request's number
    std::uint64_t finished_ = 0;     // the newest finished request's number
    std::vector<double> timesMs_;
    bool stop_ = false;
    std::thread thread_; // last: started once the members it uses exist
};

} // namespace shadelab::viewer
