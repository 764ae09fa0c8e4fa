#include "suite/suite_case.h"

#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"

namespace shadelab::suite {
namespace {

using nlohmann::json;

std::string vec3Text(const dvec3& v) { return fmt::format("{},{},{}", v.x, v.y, v.z); }

json vec3Json(const dvec3& v) { return json::array({v.x, v.y, v.z}); }
dvec3 vec3From(const json& j) {
    if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() ||
        !j[2].is_number())
        throw Error("expected three numbers");
    return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

ShadingMode modeFrom(const std::string& name) {
    for (ShadingMode mode : kAllShadingModes)
        if (name == toString(mode)) return mode;
    throw Error("mode '{}': expected flat, gouraud or phong", name);
}

} // namespace

std::string caseNameProblem(std::string_view name) {
    if (name.empty()) return "it is empty";
    std::size_t start = 0;
    while (true) {
        const std::size_t slash = std::min(name.find('/', start), name.size());
        const std::string_view part = name.substr(start, slash - start);
        if (part.empty()) return "it has an empty part (a '/' at an end, or two together)";
        if (part == "." || part == "..") return fmt::format("a part is '{}'", part);
        if (part.size() > kMaxCaseNamePart)
            return fmt::format("a part is {} bytes, more than {}", part.size(), kMaxCaseNamePart);
        for (char ch : part)
            if (!std::isalnum(static_cast<unsigned char>(ch)) &&
                std::string_view("._+-").find(ch) == std::string_view::npos)
                return "a part holds a byte other than letters, digits and ._+-";
        if (slash == name.size()) return "";
        start = slash + 1;
    }
}

json numberJson(double value) {
    return std::isinf(value) ? json(value > 0 ? "inf" : "-inf") : json(value);
}

double numberFromJson(const json& j) {
    if (j.is_string() && (j.get<std::string>() == "inf" || j.get<std::string>() == "-inf"))
        return j.get<std::string>() == "inf" ? kInfinity : -kInfinity;
    return j.get<double>();
}

std::string numberText(double value) {
    return std::isinf(value) ? (value > 0 ? "inf" : "-inf") : fmt::format("{}", value);
}

RenderSettings SuiteCase::settings() const {
    RenderSettings s;
    s.width = width;
    s.height = height;
    s.mode = mode;
    s.camera = camera.gltfCamera;
    s.eye = camera.eye;
    s.target = camera.target;
    s.viewDirection = camera.viewDirection;
    if (camera.up) s.up = *camera.up;
    if (camera.fovYDegrees) s.fovYDegrees = *camera.fovYDegrees;
    return s;
}

std::vector<std::string> SuiteCase::compareCommand() const {
    if (againstGolden()) return {};
    std::vector<std::string> words{"compare"};
    if (procedural.empty())
        words.push_back(path);
    else
        words.insert(words.end(), {"--procedural", procedural});
    words.insert(words.end(), {"--mode", toString(mode), "--backend", backend, "--against", against,
                               "--size", fmt::format("{}x{}", width, height)});
    if (camera.gltfCamera)
        words.insert(words.end(), {"--camera", std::to_string(*camera.gltfCamera)});
    if (camera.eye) words.insert(words.end(), {"--eye", vec3Text(*camera.eye)});
    if (camera.target) words.insert(words.end(), {"--target", vec3Text(*camera.target)});
    if (camera.viewDirection)
        words.insert(words.end(), {"--view-direction", vec3Text(*camera.viewDirection)});
    if (camera.up) words.insert(words.end(), {"--up", vec3Text(*camera.up)});
    if (camera.fovYDegrees)
        words.insert(words.end(), {"--fov", fmt::format("{}", *camera.fovYDegrees)});
    const CompareThresholds& t = thresholds;
    words.insert(words.end(), {"--fail", numberText(t.fail), "--failpercent",
                               numberText(t.failPercent), "--hardfail", numberText(t.hardFail),
                               "--warn", numberText(t.warn), "--warnpercent",
                               numberText(t.warnPercent), "--hardwarn", numberText(t.hardWarn)});
    return words;
}

void to_json(json& j, const SuiteCase& c) {
    json camera = {{"name", c.camera.name}};
    if (c.camera.gltfCamera) camera["gltf_camera"] = *c.camera.gltfCamera;
    if (c.camera.eye) camera["eye"] = vec3Json(*c.camera.eye);
    if (c.camera.target) camera["target"] = vec3Json(*c.camera.target);
    if (c.camera.viewDirection) camera["view_direction"] = vec3Json(*c.camera.viewDirection);
    if (c.camera.up) camera["up"] = vec3Json(*c.camera.up);
    if (c.camera.fovYDegrees) camera["fov"] = *c.camera.fovYDegrees;
    const CompareThresholds& t = c.thresholds;
    j = {{"name", c.name},
         {"model", c.model},
         {"file", c.file},
         {"path", c.path},
         {"procedural", c.procedural},
         {"mode", toString(c.mode)},
         {"backend", c.backend},
         {"against", c.against},
         {"width", c.width},
         {"height", c.height},
         {"camera", camera},
         {"thresholds",
          {{"fail", numberJson(t.fail)},
           {"failpercent", numberJson(t.failPercent)},
           {"hardfail", numberJson(t.hardFail)},
           {"warn", numberJson(t.warn)},
           {"warnpercent", numberJson(t.warnPercent)},
           {"hardwarn", numberJson(t.hardWarn)}}}};
}

void from_json(const json& j, SuiteCase& c) {
    try {
        c.name = j.at("name").get<std::string>();
        c.model = j.at("model").get<std::string>();
        c.file = j.at("file").get<std::string>();
        c.path = j.at("path").get<std::string>();
        c.procedural = j.at("procedural").get<std::string>();
        c.mode = modeFrom(j.at("mode").get<std::string>());
        c.backend = j.at("backend").get<std::string>();
        c.against = j.at("against").get<std::string>();
        c.width = j.at("width").get<int>();
        c.height = j.at("height").get<int>();
        const json& camera = j.at("camera");
        c.camera = {};
        c.camera.name = camera.at("name").get<std::string>();
        if (camera.contains("gltf_camera")) c.camera.gltfCamera = camera["gltf_camera"].get<int>();
        if (camera.contains("eye")) c.camera.eye = vec3From(camera["eye"]);
        if (camera.contains("target")) c.camera.target = vec3From(camera["target"]);
        if (camera.contains("view_direction"))
            c.camera.viewDirection = vec3From(camera["view_direction"]);
        if (camera.contains("up")) c.camera.up = vec3From(camera["up"]);
        if (camera.contains("fov")) c.camera.fovYDegrees = camera["fov"].get<double>();
        const json& t = j.at("thresholds");
        c.thresholds.fail = numberFromJson(t.at("fail"));
        c.thresholds.failPercent = numberFromJson(t.at("failpercent"));
        c.thresholds.hardFail = numberFromJson(t.at("hardfail"));
        c.thresholds.warn = numberFromJson(t.at("warn"));
        c.thresholds.warnPercent = numberFromJson(t.at("warnpercent"));
        c.thresholds.hardWarn = numberFromJson(t.at("hardwarn"));
    } catch (const json::exception& e) {
        throw Error("a malformed suite case: {}", e.what());
    }
}

std::string caseListHash(const std::vector<SuiteCase>& cases) {
    // FNV-1a, 64 bits: not for security, for telling two lists apart.
    std::uint64_t hash = 0xcbf29ce484222325ull;
    for (const SuiteCase& c : cases) {
        json described = c;
        described.erase("path");
        for (unsigned char ch : described.dump() + '\n') {
            hash ^= ch;
            hash *= 0x100000001b3ull;
        }
    }
    return fmt::format("{:016x}", hash);
}

} // namespace shadelab::suite
