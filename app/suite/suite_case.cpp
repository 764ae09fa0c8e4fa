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

// The value whose toString is `name`.
template <typename T>
T namedFrom(const std::string& name, std::initializer_list<T> values, const char* what) {
    for (T value : values)
        if (name == toString(value)) return value;
    throw Error("{} '{}' is not known", what, name);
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
    s.precision = precision;
    s.normals = normals;
    s.interpolation = interpolation;
    s.lights = lights;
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
    if (precision != Precision::Highp)
        words.insert(words.end(), {"--precision", toString(precision)});
    if (normals != NormalSource::File) words.insert(words.end(), {"--normals", toString(normals)});
    if (interpolation != Interpolation::Perspective)
        words.insert(words.end(), {"--interpolation", toString(interpolation)});
    if (lights != 1) words.insert(words.end(), {"--lights", std::to_string(lights)});
    const CompareThresholds& t = thresholds;
    words.insert(words.end(), {"--fail", numberText(t.fail), "--failpercent",
                               numberText(t.failPercent), "--hardfail", numberText(t.hardFail),
                               "--warn", numberText(t.warn), "--warnpercent",
                               numberText(t.warnPercent), "--hardwarn", numberText(t.hardWarn)});
    return words;
}

namespace {

json cameraJson(const CameraSpec& camera) {
    json j = {{"name", camera.name}};
    if (camera.gltfCamera) j["gltf_camera"] = *camera.gltfCamera;
    if (camera.eye) j["eye"] = vec3Json(*camera.eye);
    if (camera.target) j["target"] = vec3Json(*camera.target);
    if (camera.viewDirection) j["view_direction"] = vec3Json(*camera.viewDirection);
    if (camera.up) j["up"] = vec3Json(*camera.up);
    if (camera.fovYDegrees) j["fov"] = *camera.fovYDegrees;
    return j;
}

CameraSpec cameraFrom(const json& j) {
    CameraSpec camera;
    camera.name = j.at("name").get<std::string>();
    if (j.contains("gltf_camera")) camera.gltfCamera = j["gltf_camera"].get<int>();
    if (j.contains("eye")) camera.eye = vec3From(j["eye"]);
    if (j.contains("target")) camera.target = vec3From(j["target"]);
    if (j.contains("view_direction")) camera.viewDirection = vec3From(j["view_direction"]);
    if (j.contains("up")) camera.up = vec3From(j["up"]);
    if (j.contains("fov")) camera.fovYDegrees = j["fov"].get<double>();
    return camera;
}

// The keys of the suite file's `thresholds` (suite_file.cpp reads a person's spelling of them).
json thresholdsJson(const CompareThresholds& t) {
    return {{"fail", numberJson(t.fail)},
            {"failpercent", numberJson(t.failPercent)},
            {"hardfail", numberJson(t.hardFail)},
            {"warn", numberJson(t.warn)},
            {"warnpercent", numberJson(t.warnPercent)},
            {"hardwarn", numberJson(t.hardWarn)}};
}

CompareThresholds thresholdsFrom(const json& j) {
    CompareThresholds t;
    t.fail = numberFromJson(j.at("fail"));
    t.failPercent = numberFromJson(j.at("failpercent"));
    t.hardFail = numberFromJson(j.at("hardfail"));
    t.warn = numberFromJson(j.at("warn"));
    t.warnPercent = numberFromJson(j.at("warnpercent"));
    t.hardWarn = numberFromJson(j.at("hardwarn"));
    return t;
}

} // namespace

void to_json(json& j, const SuiteCase& c) {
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
         {"camera", cameraJson(c.camera)},
         {"thresholds", thresholdsJson(c.thresholds)}};
    // Only where not the default, so that a suite without these keys keeps its case-list hash.
    if (c.precision != Precision::Highp) j["precision"] = toString(c.precision);
    if (c.normals != NormalSource::File) j["normals"] = toString(c.normals);
    if (c.interpolation != Interpolation::Perspective)
        j["interpolation"] = toString(c.interpolation);
    if (c.lights != 1) j["lights"] = c.lights;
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
        c.camera = cameraFrom(j.at("camera"));
        c.thresholds = thresholdsFrom(j.at("thresholds"));
        if (j.contains("precision"))
            c.precision = namedFrom(j["precision"].get<std::string>(),
                                    {Precision::Highp, Precision::Mediump}, "precision");
        if (j.contains("normals"))
            c.normals = namedFrom(j["normals"].get<std::string>(),
                                  {NormalSource::File, NormalSource::Averaged, NormalSource::Face},
                                  "normals");
        if (j.contains("interpolation"))
            c.interpolation =
                namedFrom(j["interpolation"].get<std::string>(),
                          {Interpolation::Perspective, Interpolation::Screen}, "interpolation");
        if (j.contains("lights")) c.lights = j["lights"].get<int>();
        if (c.lights < 1 || c.lights > 16) throw Error("lights {}: expected 1 to 16", c.lights);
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
