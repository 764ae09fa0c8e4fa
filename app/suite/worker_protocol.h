#pragma once
// The lines between `shadelab suite run` and its workers (`shadelab suite worker`), one JSON
// document a line: the worker's first line {"ready": seconds}, then a request per case from the
// runner and an outcome per case from the worker. Only shadelab reads them; each struct's JSON
// has its one home here.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "compare/image_compare.h"
#include "suite/suite_case.h"

namespace shadelab::suite {

struct CaseRequest {
    SuiteCase suiteCase;
    std::string folder;        // the run's output folder
    std::string heatmap;       // where a failure's heat map goes inside it ("": none)
    std::string goldenFolder;  // the suite's goldens, for a case against its golden
    std::string golden;        // the golden image inside goldenFolder
    bool updateGolden = false; // draw and store the golden instead of comparing
    int attempt = 0;           // 0 the first run, 1.. its reruns (--reruns)
    bool hashImages = false;   // fill CaseOutcome::imageHash (suite determinism only)
};

struct CaseOutcome {
    std::string name;
    std::string status = "fail"; // pass, warn or fail; the runner adds crash, timeout and the rest
    std::optional<CompareResult> comparison;
    std::string detail; // why it failed, "golden written", a loader's warnings
    std::string driver; // "egl: OpenGL ES 3.2 Mesa 22.3.6, llvmpipe (...)"
    // The drawn images' bytes, hashed (FNV-1a, 16 hex digits; the compared image's too): what
    // `suite determinism` compares between cold runs. "" where nothing was drawn or it was not
    // asked for (CaseRequest::hashImages).
    std::string imageHash;
    double seconds = 0.0;
};

nlohmann::json toJson(const CaseRequest& request);
CaseRequest requestFrom(const nlohmann::json& j);
nlohmann::json toJson(const CaseOutcome& outcome);
CaseOutcome outcomeFrom(const nlohmann::json& j); // throws Error on a malformed outcome

// A comparison as an outcome carries it; a verdict other than pass, warn or fail is an Error,
// never read as a pass.
nlohmann::json comparisonJson(const CompareResult& result);
CompareResult comparisonFrom(const nlohmann::json& j);

// The worker's first line, "{"ready":SECONDS}\n": how long its start took.
std::string readyLine(double seconds);
double readySeconds(const std::string& line); // throws for a line that is not one
// A request's or an outcome's line, ending in '\n'.
std::string protocolLine(const nlohmann::json& message);

} // namespace shadelab::suite
