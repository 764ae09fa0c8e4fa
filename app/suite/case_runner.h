#pragma once
// What a suite worker does with one case (`shadelab suite worker`): draw it on its backend and
// on what it is compared with (another backend, or its golden image), compare the two with the
// case's thresholds, write the heat map of a failure, and say how it went. A worker keeps its
// GPU contexts, their compiled programs and the last scenes from case to case: that is what
// start-up a shell loop of `compare` pays per case.
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compare/image_compare.h"
#include "render/scene_renderer.h"
#include "suite/suite_case.h"

namespace shadelab::suite {

struct CaseRequest {
    SuiteCase suiteCase;
    std::string folder;        // the run's output folder
    std::string heatmap;       // where a failure's heat map goes inside it ("": none)
    std::string goldenFolder;  // the suite's goldens, for a case against its golden
    std::string golden;        // the golden image inside goldenFolder
    bool updateGolden = false; // draw and store the golden instead of comparing
};

struct CaseOutcome {
    std::string name;
    std::string status = "fail"; // pass, warn or fail; the runner adds crash, timeout and the rest
    std::optional<CompareResult> comparison;
    std::string detail; // why it failed, "golden written", a loader's warnings
    std::string driver; // "egl: OpenGL ES 3.2 Mesa 22.3.6, llvmpipe (...)"
    double seconds = 0.0;
};

nlohmann::json toJson(const CaseRequest& request);
CaseRequest requestFrom(const nlohmann::json& j);
nlohmann::json toJson(const CaseOutcome& outcome);
CaseOutcome outcomeFrom(const nlohmann::json& j); // throws Error on a malformed outcome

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
    render::SceneRenderer& rendererFor(const std::string& backend, const Scene& scene);

    render::GpuContexts contexts_{true};
    std::string sceneKey_;
    std::unique_ptr<Scene> scene_;
    std::string sceneWarnings_;
    std::map<std::string, std::unique_ptr<render::SceneRenderer>>
        renderers_; // of scene_, by backend
};

// The worker's loop: first the `backends` started and a line {"ready": seconds} on `out`,
// then a request per line on `in`, an outcome per line on `out`, until `in` ends. A test-only
// hook (SHADELAB_SUITE_WORKER_FAULT=abort:CASE or
// sleep:CASE, docs/suite.md) makes it abort or hang on the named case.
int runWorker(std::istream& in, int out, const std::vector<std::string>& backends);

} // namespace shadelab::suite
