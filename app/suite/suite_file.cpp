#include "suite/suite_file.h"

#include <glob.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <map>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"
#include "core/files.h"
#include "core/image.h"
#include "core/inside.h"
#include "core/json_read.h"
#include "core/suggest.h"
#include "core/text.h"
#include "render/backend.h"
#include "scene/procedural_scene.h"

namespace shadelab::suite {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr std::uintmax_t kMaxSuiteFileBytes = 16u << 20; // a suite is text a person writes
constexpr std::size_t kMaxSuiteDepth = 256;              // toml++'s TOML_MAX_NESTED_VALUES
// More cases than any corpus needs (dEQP's GLES suites hold about half as many), and few enough
// to list in memory: a file whose lists multiply past it is refused before it is expanded.
constexpr std::uintmax_t kMaxCases = 1'000'000;

// TOML's values as JSON's, so that one reader checks both formats.
json toJson(const toml::node& node, const std::string& where) {
    if (const toml::table* table = node.as_table()) {
        json object = json::object();
        for (auto&& [key, value] : *table)
            object[std::string(key.str())] = toJson(value, where + "." + std::string(key.str()));
        return object;
    }
    if (const toml::array* array = node.as_array()) {
        json list = json::array();
        for (const toml::node& value : *array)
            list.push_back(toJson(value, where));
        return list;
    }
    if (const auto* s = node.as_string()) return s->get();
    if (const auto* i = node.as_integer()) return i->get();
    if (const auto* f = node.as_floating_point()) return f->get();
    if (const auto* b = node.as_boolean()) return b->get();
    throw Error("{}: dates and times mean nothing in a suite", where);
}

// toml++ 3.3 (Debian 12's) reaches __builtin_unreachable(), undefined behaviour, when it asks
// whether one of these code points is whitespace, which it asks in places a stranger's file
// decides (upstream marzer/tomlplusplus#295, fixed after 3.3.0). A TOML suite holding one is
// refused before toml++ sees it: the same text in JSON, or the character as a \uXXXX escape in
// a string, reads as the user meant.
void refuseWhatTomlPlusPlusMishandles(std::string_view text, const std::string& file) {
    constexpr std::pair<char32_t, char32_t> kMishandled[] = {
        {0xA1, 0x499}, {0x2C5E, 0x2FFF}, {0x3001, 0x3057}, {0xFB26, 0xFEFE}};
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < text.size(); ++column) {
        const auto byte = static_cast<unsigned char>(text[i]);
        if (byte == '\n') ++line, column = 0;
        const int length = byte < 0x80           ? 1
                           : (byte >> 5) == 0x6  ? 2
                           : (byte >> 4) == 0xE  ? 3
                           : (byte >> 3) == 0x1E ? 4
                                                 : 1;
        if (length == 1 || i + static_cast<std::size_t>(length) >
                               text.size()) { // ASCII, or not UTF-8: toml++ says so
            ++i;
            continue;
        }
        char32_t code = byte & (0x7F >> length);
        for (int k = 1; k < length; ++k)
            code = code << 6 |
                   (static_cast<unsigned char>(text[i + static_cast<std::size_t>(k)]) & 0x3F);
        for (const auto& [low, high] : kMishandled)
            if (code >= low && code <= high)
                throw Error("{}:{}:{}: U+{:04X} ('{}'): this TOML reader (toml++ 3.3) cannot read "
                            "it safely; write its "
                            "escape sequence in a quoted string, or the suite in JSON",
                            file, line, column, static_cast<std::uint32_t>(code),
                            text.substr(i, static_cast<std::size_t>(length)));
        i += static_cast<std::size_t>(length);
    }
}

json readDocument(const fs::path& file) {
    const std::vector<std::uint8_t> bytes =
        readRegularFile(file, kMaxSuiteFileBytes, file.string());
    const std::string text(bytes.begin(), bytes.end());
    const std::string extension = file.extension().string();
    if (extension == ".json")
        return parseStrangerJson(text, kMaxSuiteDepth, file.string()); // as TOML's limit
    if (extension != ".toml") throw Error("{}: a suite file is .toml or .json", file.string());
    refuseWhatTomlPlusPlusMishandles(text, file.string());
    try {
        return toJson(toml::parse(text, file.string()), "");
    } catch (const toml::parse_error& e) {
        throw Error("{}:{}:{}: {}", file.string(), e.source().begin.line, e.source().begin.column,
                    e.description());
    }
}

// Reads the suite document, each problem reported as "FILE: where: what".
class Reader {
public:
    // `file` absolute (what paths are relative to), `shown` as the user typed it (what the
    // messages name).
    Reader(const fs::path& file, const fs::path& shown)
        : file_(shown), folder_(file.parent_path()) {}

    [[noreturn]] void fail(const std::string& where, const std::string& what) const {
        throw Error("{}: {}{}", file_.string(), where.empty() ? "" : where + ": ", what);
    }

    void onlyKeys(const json& object, const std::string& where,
                  const std::vector<std::string>& known) const {
        if (!object.is_object()) fail(where, "expected a table");
        for (const auto& [key, value] : object.items())
            if (std::find(known.begin(), known.end(), key) == known.end())
                fail(where, fmt::format("unknown key '{}'{}", key, didYouMean(key, known)));
    }

    std::string string(const json& value, const std::string& where) const {
        if (!value.is_string()) fail(where, "expected a string");
        return value.get<std::string>();
    }

    std::vector<std::string> strings(const json& value, const std::string& where) const {
        if (!value.is_array() || value.empty())
            fail(where, "expected a list of one or more strings");
        std::vector<std::string> list;
        for (const json& item : value) {
            const std::string text = string(item, where);
            if (std::find(list.begin(), list.end(), text) != list.end())
                fail(where, fmt::format("'{}' is listed twice", text));
            list.push_back(text);
        }
        return list;
    }

    dvec3 vector3(const json& value, const std::string& where) const {
        if (!value.is_array() || value.size() != 3 ||
            !std::all_of(value.begin(), value.end(), [](const json& v) {
                return v.is_number() && std::isfinite(v.get<double>());
            }))
            fail(where, "expected three finite numbers, [x, y, z]");
        return {value[0].get<double>(), value[1].get<double>(), value[2].get<double>()};
    }

    double threshold(const json& value, const std::string& where) const {
        if (value.is_string()) {
            const std::string text = value.get<std::string>();
            if (text == "inf") return kInfinity;
            return parseThreshold(file_.string() + ": " + where, text);
        }
        if (!value.is_number() || !(value.get<double>() >= 0.0))
            fail(where, "expected a number >= 0, 'N/255' or 'inf'");
        return value.get<double>();
    }

    const fs::path& file() const { return file_; }
    const fs::path& folder() const { return folder_; }

private:
    fs::path file_, folder_;
};

// What [defaults] or a model may set, the model's keys over the defaults'.
struct CaseSettings {
    std::vector<ShadingMode> modes{std::begin(kAllShadingModes), std::end(kAllShadingModes)};
    std::vector<std::string> backends{"egl"};
    std::string against = "cpu";
    std::vector<std::pair<int, int>> sizes{{96, 72}};
    std::vector<std::string> cameras{"default"};
    CompareThresholds thresholds = rendererAgreementThresholds();
    // How the shading is computed (render's --precision, --normals, --interpolation, --lights):
    // a case's name has a part for each that is not the default.
    std::vector<Precision> precisions{Precision::Highp};
    std::vector<NormalSource> normals{NormalSource::File};
    std::vector<Interpolation> interpolations{Interpolation::Perspective};
    std::vector<int> lights{1};
};
const std::vector<std::string> kSettingKeys{"modes",          "backends",   "against",    "sizes",
                                            "cameras",        "thresholds", "precisions", "normals",
                                            "interpolations", "lights"};

// A list of names, each one of `values`' toString names: the values in the listed order.
template <typename T, std::size_t N>
std::vector<T> readNamed(const Reader& r, const json& value, const std::string& where,
                         const T (&values)[N]) {
    std::vector<std::string> names;
    for (const T& v : values)
        names.emplace_back(toString(v));
    std::vector<T> out;
    for (const std::string& name : r.strings(value, where)) {
        const auto known = std::find(names.begin(), names.end(), name);
        if (known == names.end()) r.fail(where, notOneOf(name, names));
        out.push_back(values[known - names.begin()]);
    }
    return out;
}

std::vector<int> readLights(const Reader& r, const json& value, const std::string& where) {
    if (!value.is_array() || value.empty()) r.fail(where, "expected a list of light counts");
    std::vector<int> counts;
    for (const json& item : value) {
        if (!item.is_number_integer() || item.get<long long>() < 1 || item.get<long long>() > 16)
            r.fail(where, "a light count is a whole number from 1 to 16");
        const int count = item.get<int>();
        if (std::find(counts.begin(), counts.end(), count) != counts.end())
            r.fail(where, fmt::format("{} is listed twice", count));
        counts.push_back(count);
    }
    return counts;
}

// A backend's name, or kAgainstGolden.
std::string readAgainst(const Reader& r, const json& value, const std::string& where) {
    std::string against = r.string(value, where);
    if (against != kAgainstGolden) {
        std::vector<std::string> names = render::backendNames();
        names.push_back(kAgainstGolden);
        if (const std::string refusal = notOneOf(against, names); !refusal.empty())
            r.fail(where, refusal);
    }
    return against;
}

std::vector<std::pair<int, int>> readSizes(const Reader& r, const json& value,
                                           const std::string& where) {
    std::vector<std::pair<int, int>> sizes;
    for (const std::string& text : r.strings(value, where)) {
        const auto x = text.find('x');
        int width = 0, height = 0;
        const char* begin = text.data();
        const char* end = begin + text.size();
        const bool ok =
            x != std::string::npos && std::from_chars(begin, begin + x, width).ptr == begin + x &&
            std::from_chars(begin + x + 1, end, height).ptr == end && width > 0 && height > 0;
        if (!ok)
            r.fail(where, fmt::format("'{}' is not WIDTHxHEIGHT, two positive integers", text));
        checkImageSize(width, height, r.file().string() + ": " + where);
        sizes.emplace_back(width, height);
    }
    return sizes;
}

// Names of "default" or of [cameras].
std::vector<std::string> readCameraNames(const Reader& r, const json& value,
                                         const std::string& where,
                                         const std::map<std::string, CameraSpec>& cameras) {
    std::vector<std::string> names = r.strings(value, where);
    std::vector<std::string> known{"default"};
    for (const auto& [name, camera] : cameras)
        known.push_back(name);
    for (const std::string& name : names)
        if (name != "default" && !cameras.contains(name))
            r.fail(where,
                   fmt::format("no camera '{}' in [cameras]{}", name, didYouMean(name, known)));
    return names;
}

// The thresholds `t` gives, over `thresholds`.
void readThresholds(const Reader& r, const json& t, const std::string& at,
                    CompareThresholds& thresholds) {
    r.onlyKeys(t, at, {"fail", "failpercent", "hardfail", "warn", "warnpercent", "hardwarn"});
    if (t.contains("fail")) thresholds.fail = r.threshold(t["fail"], at + ".fail");
    if (t.contains("failpercent"))
        thresholds.failPercent = r.threshold(t["failpercent"], at + ".failpercent");
    if (t.contains("hardfail")) thresholds.hardFail = r.threshold(t["hardfail"], at + ".hardfail");
    if (t.contains("warn")) thresholds.warn = r.threshold(t["warn"], at + ".warn");
    if (t.contains("warnpercent"))
        thresholds.warnPercent = r.threshold(t["warnpercent"], at + ".warnpercent");
    if (t.contains("hardwarn")) thresholds.hardWarn = r.threshold(t["hardwarn"], at + ".hardwarn");
}

void applySettings(const Reader& r, const json& object, const std::string& where,
                   const std::map<std::string, CameraSpec>& cameras, CaseSettings& s) {
    if (object.contains("modes"))
        s.modes = readNamed(r, object["modes"], where + ".modes", kAllShadingModes);
    if (object.contains("backends")) {
        s.backends = r.strings(object["backends"], where + ".backends");
        for (const std::string& name : s.backends)
            render::parseBackendName(name, r.file().string() + ": " + where + ".backends");
    }
    if (object.contains("against"))
        s.against = readAgainst(r, object["against"], where + ".against");
    if (object.contains("sizes")) s.sizes = readSizes(r, object["sizes"], where + ".sizes");
    if (object.contains("cameras"))
        s.cameras = readCameraNames(r, object["cameras"], where + ".cameras", cameras);
    if (object.contains("thresholds"))
        readThresholds(r, object["thresholds"], where + ".thresholds", s.thresholds);
    static constexpr Precision kPrecisions[] = {Precision::Highp, Precision::Mediump};
    static constexpr NormalSource kNormals[] = {NormalSource::File, NormalSource::Averaged,
                                                NormalSource::Face};
    static constexpr Interpolation kInterpolations[] = {Interpolation::Perspective,
                                                        Interpolation::Screen};
    if (object.contains("precisions"))
        s.precisions = readNamed(r, object["precisions"], where + ".precisions", kPrecisions);
    if (object.contains("normals"))
        s.normals = readNamed(r, object["normals"], where + ".normals", kNormals);
    if (object.contains("interpolations"))
        s.interpolations =
            readNamed(r, object["interpolations"], where + ".interpolations", kInterpolations);
    if (object.contains("lights")) s.lights = readLights(r, object["lights"], where + ".lights");
}

CameraSpec readCamera(const Reader& r, const std::string& name, const json& object) {
    const std::string where = "cameras." + name;
    r.onlyKeys(object, where, {"eye", "target", "view_direction", "up", "fov", "gltf_camera"});
    CameraSpec camera;
    camera.name = name;
    if (object.contains("gltf_camera")) {
        if (!object["gltf_camera"].is_number_integer() ||
            object["gltf_camera"].get<long long>() < 0 ||
            object["gltf_camera"].get<long long>() > 1'000'000)
            r.fail(where + ".gltf_camera", "expected a camera index, 0 or more");
        if (object.size() > 1)
            r.fail(where, "gltf_camera takes the file's camera whole: give it alone");
        camera.gltfCamera = object["gltf_camera"].get<int>();
    }
    if (object.contains("eye")) camera.eye = r.vector3(object["eye"], where + ".eye");
    if (object.contains("target")) camera.target = r.vector3(object["target"], where + ".target");
    if (object.contains("view_direction")) {
        if (camera.eye) r.fail(where, "give eye or view_direction, not both");
        camera.viewDirection = r.vector3(object["view_direction"], where + ".view_direction");
        if (glm::length(*camera.viewDirection) == 0.0)
            r.fail(where + ".view_direction", "must not be zero");
    }
    if (object.contains("up")) {
        camera.up = r.vector3(object["up"], where + ".up");
        if (glm::length(*camera.up) == 0.0) r.fail(where + ".up", "must not be zero");
    }
    if (object.contains("fov")) {
        const json& fov = object["fov"];
        if (!fov.is_number() || !(fov.get<double>() > 0.0 && fov.get<double>() < 180.0))
            r.fail(where + ".fov", "expected degrees between 0 and 180");
        camera.fovYDegrees = fov.get<double>();
    }
    return camera;
}

// A name usable in a case name and as a file name on any system (goldens are committed and
// checked out elsewhere): letters, digits and ._+- kept, a procedural spec's ':' becomes '-'
// (sphere:16 -> sphere-16), the rest '_'.
std::string nameFrom(const std::string& text) {
    std::string name;
    for (char ch : text)
        name += (std::isalnum(static_cast<unsigned char>(ch)) ||
                 std::string_view("._+-").find(ch) != std::string_view::npos)
                    ? ch
                : ch == ':' ? '-'
                            : '_';
    if (name.empty() || name == "." || name == "..") name = "_" + name;
    return name;
}

struct Model {
    std::string name, file, path, procedural;
    CaseSettings settings;
    bool named = false; // the suite gave the name
    std::string where;
};

// The folder glob() could not read first, for the message (glob's error callback has no
// context argument; suites are read one at a time).
thread_local std::string gUnreadable;
extern "C" int noteUnreadable(const char* path, int error) {
    if (gUnreadable.empty()) gUnreadable = fmt::format("{} ({})", path, std::strerror(error));
    return 0; // go on: a readable match elsewhere still counts
}

std::vector<std::string> globFiles(const Reader& r, const std::string& pattern,
                                   const std::string& where) {
    const fs::path full =
        fs::path(pattern).is_absolute() ? fs::path(pattern) : r.folder() / pattern;
    glob_t found{};
    gUnreadable.clear();
    const int status = ::glob(full.c_str(), 0, noteUnreadable, &found);
    std::vector<std::string> files;
    if (status == 0)
        for (std::size_t i = 0; i < found.gl_pathc; ++i)
            files.emplace_back(found.gl_pathv[i]);
    ::globfree(&found);
    if (status == GLOB_NOSPACE) throw std::bad_alloc();
    if (files.empty())
        r.fail(where,
               fmt::format("'{}' matches no file{}", excerpt(pattern),
                           gUnreadable.empty()
                               ? ""
                               : fmt::format(" (a folder could not be read: {})", gUnreadable)));
    std::sort(files.begin(), files.end());
    for (const std::string& file : files)
        requireRegularFile(file, r.file().string() + ": " + where + ": " + file);
    return files;
}

// The goldens' folder, absolute. Inside the suite's folder: --update-goldens writes there, and
// a suite is a stranger's file.
fs::path goldensFolder(const Reader& r, const json& document) {
    std::string goldens =
        document.contains("goldens") ? r.string(document["goldens"], "goldens") : "goldens";
    while (goldens.size() > 1 && goldens.back() == '/')
        goldens.pop_back();
    if (const std::string problem = insideProblem(goldens); !problem.empty())
        r.fail("goldens", fmt::format("'{}' {}: the goldens are a folder inside the suite's folder",
                                      excerpt(goldens), problem));
    return (r.folder() / goldens).lexically_normal();
}

// [cameras]: the named cameras.
std::map<std::string, CameraSpec> readCameras(const Reader& r, const json& document) {
    std::map<std::string, CameraSpec> cameras;
    if (!document.contains("cameras")) return cameras;
    const json& table = document["cameras"];
    if (!table.is_object()) r.fail("cameras", "expected a table of named cameras");
    for (const auto& [name, camera] : table.items()) {
        if (name == "default" || nameFrom(name) != name)
            r.fail("cameras." + name,
                   "a camera's name is letters, digits and ._+-, and not 'default'");
        cameras[name] = readCamera(r, name, camera);
    }
    return cameras;
}

// One [[models]] entry: a procedural model, or a path's (a glob's) models, appended to `models`.
void readModel(const Reader& r, const json& entry, const std::string& where,
               const std::vector<std::string>& modelKeys, const CaseSettings& defaults,
               const std::map<std::string, CameraSpec>& cameras, std::vector<Model>& models) {
    r.onlyKeys(entry, where, modelKeys);
    CaseSettings settings = defaults;
    applySettings(r, entry, where, cameras, settings);
    const bool hasPath = entry.contains("path"), hasProcedural = entry.contains("procedural");
    if (hasPath == hasProcedural) r.fail(where, "give a path or a procedural spec (one of them)");
    std::optional<std::string> given;
    if (entry.contains("name")) {
        given = r.string(entry["name"], where + ".name");
        if (nameFrom(*given) != *given)
            r.fail(where + ".name",
                   fmt::format("'{}': a name is letters, digits and ._+-", *given));
    }
    if (hasProcedural) {
        const std::string spec = r.string(entry["procedural"], where + ".procedural");
        try {
            parseProceduralSpec(spec);
        } catch (const Error& e) {
            r.fail(where + ".procedural", e.what());
        }
        models.push_back(
            {given.value_or(nameFrom(spec)), "", "", spec, settings, given.has_value(), where});
        return;
    }
    const std::string pattern = r.string(entry["path"], where + ".path");
    const std::vector<std::string> files = globFiles(r, pattern, where + ".path");
    if (given && files.size() > 1)
        r.fail(where + ".name", fmt::format("'{}' matches {} files: one name cannot name them all",
                                            pattern, files.size()));
    for (const std::string& found : files) {
        const fs::path absolute = fs::path(found).lexically_normal();
        const std::string relative = absolute.lexically_relative(r.folder()).string();
        models.push_back({given.value_or(nameFrom(absolute.stem().string())), relative,
                          absolute.string(), "", settings, given.has_value(), where});
    }
}

// [[models]], each with [defaults] under its own settings.
std::vector<Model> readModels(const Reader& r, const json& document, const CaseSettings& defaults,
                              const std::map<std::string, CameraSpec>& cameras) {
    if (!document.contains("models") || !document["models"].is_array() ||
        document["models"].empty())
        r.fail("models", "expected one or more [[models]]");
    std::vector<std::string> modelKeys{"path", "procedural", "name"};
    modelKeys.insert(modelKeys.end(), kSettingKeys.begin(), kSettingKeys.end());
    std::vector<Model> models;
    for (std::size_t index = 0; index < document["models"].size(); ++index)
        readModel(r, document["models"][index], fmt::format("models[{}]", index), modelKeys,
                  defaults, cameras, models);
    return models;
}

// Files of one stem in different folders take their folders' names in front, as many as it
// takes to tell them apart: BoxTextured-glTF.BoxTextured, BoxTextured-glTF-Binary.BoxTextured.
void nameByFolders(std::vector<Model>& models) {
    for (int depth = 1; depth < 8; ++depth) {
        std::map<std::string, int> uses;
        for (const Model& m : models)
            ++uses[m.name];
        bool clash = false;
        for (Model& m : models) {
            if (uses[m.name] < 2 || m.named || m.path.empty()) continue;
            clash = true;
            fs::path folder = fs::path(m.path).parent_path();
            std::string name = nameFrom(fs::path(m.path).stem().string());
            for (int d = 0; d < depth && !folder.filename().empty();
                 ++d, folder = folder.parent_path())
                name = nameFrom(folder.filename().string()) + "." + name;
            m.name = name;
        }
        if (!clash) break;
    }
}

void refuseSameNames(const Reader& r, const std::vector<Model>& models) {
    std::map<std::string, const Model*> byName;
    for (const Model& m : models) {
        const auto [it, fresh] = byName.emplace(m.name, &m);
        if (!fresh)
            r.fail(m.where,
                   fmt::format("two models are named '{}' ({} and {}): give them a name", m.name,
                               it->second->file.empty() ? it->second->procedural : it->second->file,
                               m.file.empty() ? m.procedural : m.file));
    }
}

void refuseTooManyCases(const Reader& r, const std::vector<Model>& models) {
    std::uintmax_t total = 0;
    for (const Model& m : models) {
        // In double: eight factors of up to the file's size each cannot overflow it.
        const CaseSettings& s = m.settings;
        const double count =
            static_cast<double>(s.modes.size()) * static_cast<double>(s.backends.size()) *
            static_cast<double>(s.sizes.size()) * static_cast<double>(s.cameras.size()) *
            static_cast<double>(s.precisions.size()) * static_cast<double>(s.normals.size()) *
            static_cast<double>(s.interpolations.size()) * static_cast<double>(s.lights.size());
        if (count > static_cast<double>(kMaxCases) ||
            (total += static_cast<std::uintmax_t>(count)) > kMaxCases)
            r.fail(m.where, fmt::format("the suite expands to more than {} cases", kMaxCases));
    }
}

// One case for each precision, normals, interpolation and light count of `m` (the last varying
// fastest), each a part of its name where it is not the default.
void expandShading(const Reader& r, const Model& m, const SuiteCase& base,
                   std::vector<SuiteCase>& cases) {
    for (Precision precision : m.settings.precisions)
        for (NormalSource normals : m.settings.normals)
            for (Interpolation interpolation : m.settings.interpolations)
                for (int lights : m.settings.lights) {
                    SuiteCase c = base;
                    c.precision = precision;
                    c.normals = normals;
                    c.interpolation = interpolation;
                    c.lights = lights;
                    // (fmt, not "/" + std::string: GCC 12 warns -Wrestrict on the latter)
                    if (precision != Precision::Highp)
                        c.name += fmt::format("/{}", toString(precision));
                    if (normals != NormalSource::File)
                        c.name += fmt::format("/{}", toString(normals));
                    if (interpolation != Interpolation::Perspective)
                        c.name += fmt::format("/{}", toString(interpolation));
                    if (lights != 1) c.name += fmt::format("/lights-{}", lights);
                    if (const std::string problem = caseNameProblem(c.name); !problem.empty())
                        r.fail(m.where, fmt::format("the case name '{}' cannot be used: {}",
                                                    excerpt(c.name), problem));
                    cases.push_back(std::move(c));
                }
}

// A model's cases, appended to `cases`: its modes, backends, sizes and cameras in their listed
// order.
void expandModel(const Reader& r, const Model& m, const std::map<std::string, CameraSpec>& cameras,
                 std::vector<SuiteCase>& cases) {
    for (const std::string& backend : m.settings.backends) {
        if (backend == m.settings.against)
            r.fail(
                m.where,
                fmt::format("backend {} is compared with itself: pick another `against`", backend));
    }
    for (ShadingMode mode : m.settings.modes)
        for (const std::string& backend : m.settings.backends)
            for (const auto& [width, height] : m.settings.sizes)
                for (const std::string& cameraName : m.settings.cameras) {
                    SuiteCase c;
                    c.model = m.name;
                    c.file = m.file;
                    c.path = m.path;
                    c.procedural = m.procedural;
                    c.mode = mode;
                    c.backend = backend;
                    c.against = m.settings.against;
                    c.width = width;
                    c.height = height;
                    if (cameraName != "default") c.camera = cameras.at(cameraName);
                    c.thresholds = m.settings.thresholds;
                    // A case name's parts are file names ([A-Za-z0-9._+-]): egl:softpipe is
                    // named egl-softpipe.
                    std::string backendPart = backend;
                    std::replace(backendPart.begin(), backendPart.end(), ':', '-');
                    c.name = fmt::format("{}/{}/{}/{}x{}/{}", m.name, toString(mode), backendPart,
                                         width, height, cameraName);
                    expandShading(r, m, c, cases);
                }
}

} // namespace

fs::path Suite::goldenFor(const SuiteCase& c) const { return goldens / (c.name + ".png"); }

Suite expandSuite(const json& document, const fs::path& suiteFile) {
    const fs::path file = fs::absolute(suiteFile).lexically_normal();
    const Reader r(file, suiteFile);
    r.onlyKeys(document, "", {"name", "goldens", "defaults", "cameras", "models"});
    Suite suite;
    suite.file = file;
    suite.name =
        document.contains("name") ? r.string(document["name"], "name") : file.stem().string();
    suite.goldens = goldensFolder(r, document);
    const std::map<std::string, CameraSpec> cameras = readCameras(r, document);
    CaseSettings defaults;
    if (document.contains("defaults")) {
        r.onlyKeys(document["defaults"], "defaults", kSettingKeys);
        applySettings(r, document["defaults"], "defaults", cameras, defaults);
    }
    std::vector<Model> models = readModels(r, document, defaults, cameras);
    nameByFolders(models);
    refuseSameNames(r, models);
    refuseTooManyCases(r, models);
    for (const Model& m : models)
        expandModel(r, m, cameras, suite.cases);
    suite.hash = caseListHash(suite.cases);
    return suite;
}

Suite loadSuite(const fs::path& file) { return expandSuite(readDocument(file), file); }

} // namespace shadelab::suite
