#include "suite/worker_protocol.h"

#include "core/error.h"
#include "core/text.h"

namespace shadelab::suite {

using nlohmann::json;

json comparisonJson(const CompareResult& r) {
    json j = {{"width", r.width},
              {"height", r.height},
              {"max_error", r.maxError},
              {"max_x", r.maxX},
              {"max_y", r.maxY},
              {"mean_error", r.meanError},
              {"rmse", r.rmse},
              {"psnr", numberJson(r.psnr)},
              {"failing_pixels", r.failingPixels},
              {"warning_pixels", r.warningPixels},
              {"verdict", toString(r.verdict)}};
    if (r.coveredOnlyInA) j["only_first"] = *r.coveredOnlyInA;
    if (r.coveredOnlyInB) j["only_second"] = *r.coveredOnlyInB;
    return j;
}

namespace {

CompareVerdict verdictFrom(const std::string& verdict) {
    for (CompareVerdict known : {CompareVerdict::Fail, CompareVerdict::Warn, CompareVerdict::Pass})
        if (verdict == toString(known)) return known;
    throw Error("suite worker: a comparison of verdict '{}'",
                excerpt(verdict)); // never read as a pass
}

} // namespace

CompareResult comparisonFrom(const json& j) {
    CompareResult r;
    r.width = j.at("width").get<int>();
    r.height = j.at("height").get<int>();
    r.maxError = j.at("max_error").get<double>();
    r.maxX = j.at("max_x").get<int>();
    r.maxY = j.at("max_y").get<int>();
    r.meanError = j.at("mean_error").get<double>();
    r.rmse = j.at("rmse").get<double>();
    r.psnr = numberFromJson(j.at("psnr"));
    r.failingPixels = j.at("failing_pixels").get<std::size_t>();
    r.warningPixels = j.at("warning_pixels").get<std::size_t>();
    r.verdict = verdictFrom(j.at("verdict").get<std::string>());
    if (j.contains("only_first")) r.coveredOnlyInA = j["only_first"].get<std::size_t>();
    if (j.contains("only_second")) r.coveredOnlyInB = j["only_second"].get<std::size_t>();
    return r;
}

json toJson(const CaseRequest& r) {
    return {{"case", r.suiteCase},  {"folder", r.folder},
            {"heatmap", r.heatmap}, {"golden_folder", r.goldenFolder},
            {"golden", r.golden},   {"update_golden", r.updateGolden},
            {"attempt", r.attempt}, {"hash_images", r.hashImages}};
}

CaseRequest requestFrom(const json& j) {
    try {
        return {.suiteCase = j.at("case").get<SuiteCase>(),
                .folder = j.at("folder").get<std::string>(),
                .heatmap = j.at("heatmap").get<std::string>(),
                .goldenFolder = j.at("golden_folder").get<std::string>(),
                .golden = j.at("golden").get<std::string>(),
                .updateGolden = j.at("update_golden").get<bool>(),
                .attempt = j.value("attempt", 0),
                .hashImages = j.value("hash_images", false)};
    } catch (const json::exception& e) {
        throw Error("suite worker: a malformed request: {}", e.what());
    }
}

json toJson(const CaseOutcome& o) {
    json j = {{"name", o.name},
              {"status", o.status},
              {"detail", o.detail},
              {"driver", o.driver},
              {"seconds", o.seconds}};
    if (o.comparison) j["comparison"] = comparisonJson(*o.comparison);
    if (!o.imageHash.empty()) j["image_hash"] = o.imageHash;
    return j;
}

CaseOutcome outcomeFrom(const json& j) {
    try {
        CaseOutcome o;
        o.name = j.at("name").get<std::string>();
        o.status = j.at("status").get<std::string>();
        o.detail = j.at("detail").get<std::string>();
        o.driver = j.at("driver").get<std::string>();
        o.seconds = j.at("seconds").get<double>();
        if (j.contains("comparison")) o.comparison = comparisonFrom(j["comparison"]);
        o.imageHash = j.value("image_hash", "");
        if (o.status != "pass" && o.status != "warn" && o.status != "fail")
            throw Error("suite worker: an outcome of status '{}'", o.status);
        return o;
    } catch (const json::exception& e) {
        throw Error("suite worker: a malformed outcome: {}", e.what());
    }
}

std::string readyLine(double seconds) { return protocolLine(json{{"ready", seconds}}); }

double readySeconds(const std::string& line) { return json::parse(line).at("ready").get<double>(); }

std::string protocolLine(const json& message) { return message.dump() + '\n'; }

} // namespace shadelab::suite
