#pragma once
// What a suite worker does with one case (`shadelab suite worker`): draw it on its backend and
// on what it is compared with (another backend, or its golden image), compare the two with the
// case's thresholds, write the heat map of a failure, and say how it went. A worker keeps its
// GPU contexts, their compiled programs and the last scenes from case to case: that is what
// start-up a shell loop of `compare` pays per case.
#include <istream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "render/scene_renderer.h"
#include "suite/worker_protocol.h"

namespace shadelab::suite {

class CaseRunner {
public:
    CaseRunner();
    ~CaseRunner();
    // Never throws for the case's own problems (a model that will not load, a backend that
    // cannot start, a missing golden): they are the outcome's fail and detail.
    CaseOutcome run(const CaseRequest& request);
    // Opens the image module, and starts the GPU backends among `backends` (their contexts, the
    // driver's first compile, the untextured programs), so that a worker's start-up is not
    // charged to its first case. A backend that cannot start is left to that case to report.
    void startBackends(const std::vector<std::string>& backends);

private:
    const Scene& sceneFor(const SuiteCase& c, std::string& warnings);
    // The case's drawing, and what it is compared with, into `outcome`; throws Error for the
    // case's own problems.
    void drawAndCompare(const CaseRequest& request, const Scene& scene, CaseOutcome& outcome);
    render::SceneRenderer& rendererFor(const std::string& backend, const Scene& scene);

    render::GpuContexts contexts_{true};
    std::string sceneKey_;
    std::unique_ptr<Scene> scene_;
    std::string sceneWarnings_;
    std::map<std::string, std::unique_ptr<render::SceneRenderer>>
        renderers_; // of scene_, by backend
};

// The worker's loop (worker_protocol.h): first the `backends` started and its ready line on
// `out`, then a request per line on `in`, an outcome per line on `out`, until `in` ends. A
// test-only hook (SHADELAB_SUITE_WORKER_FAULT=abort:CASE or sleep:CASE, docs/suite.md) makes it
// abort or hang on the named case.
int runWorker(std::istream& in, int out, const std::vector<std::string>& backends);

} // namespace shadelab::suite
