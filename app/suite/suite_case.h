#pragma once
// One case of a suite: a model drawn in one mode on one backend at one size from one camera,
// compared with another backend or a stored golden. Its name, model/mode/backend/size/camera
// ("teapot/phong/egl/96x72/default"), is stable: the same suite file expands to the same names
// in the same order on every machine, so results, baselines and shards can refer to them.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/image_compare.h"
#include "core/math.h"
#include "shading/settings.h"

namespace shadelab::suite {

// How a case places its camera: the framing camera (from the default direction, or from
// `viewDirection`), an explicit lookAt, or the file's glTF camera N.
struct CameraSpec {
    std::string name = "default";
    std::optional<int> gltfCamera;
    std::optional<dvec3> eye, target, viewDirection, up;
    std::optional<double> fovYDegrees;
};

inline constexpr const char* kAgainstGolden = "golden";

struct SuiteCase {
    std::string name;       // "teapot/phong/egl/96x72/default"
    std::string model;      // the model's name in the suite ("teapot")
    std::string file;       // the glTF file as the suite found it, relative to the suite's folder
    std::string path;       // the same, absolute (not part of the hash: shards run elsewhere)
    std::string procedural; // the --procedural spec; empty for a file
    ShadingMode mode = ShadingMode::Phong;
    std::string backend = "egl";
    std::string against = "cpu"; // a backend name, or kAgainstGolden
    int width = 96, height = 72;
    CameraSpec camera;
    CompareThresholds thresholds = rendererAgreementThresholds();
    // The shading's settings (suite keys precisions, normals, interpolations, lights); a value
    // other than the default is a part of the name ("teapot/phong/egl/96x72/default/mediump").
    Precision precision = Precision::Highp;
    NormalSource normals = NormalSource::File;
    Interpolation interpolation = Interpolation::Perspective;
    int lights = 1;

    bool againstGolden() const { return against == kAgainstGolden; }
    // The settings the case renders with (everything else at render's defaults).
    RenderSettings settings() const;
    // The same case as a `shadelab compare` command line (the words after the program name),
    // for a person reproducing a result and for the shell-loop measurement; empty for a case
    // against a golden, which no single command does.
    std::vector<std::string> compareCommand() const;
};

// "" when `name` is a case name as a suite expands them: parts joined by '/', each 1 to 200
// bytes of letters, digits and ._+- and neither "." nor "..". So a case name is also a relative
// path that stays inside its folder (heatmaps/NAME.png, logs/NAME.log, goldens/NAME.png) and
// fits a file name. Otherwise what is wrong with it.
std::string caseNameProblem(std::string_view name);
inline constexpr std::size_t kMaxCaseNamePart = 200;

void to_json(nlohmann::json& j, const SuiteCase& c);
void from_json(const nlohmann::json& j, SuiteCase& c); // throws Error on a malformed case

// JSON and CSV have no infinity (an unlimited hardfail, an identical image's PSNR): +-inf
// travels as "inf" / "-inf", any other value as itself, in text as the shortest form that
// reads back as the same double (what compare's options, the worker's lines and results.csv use).
nlohmann::json numberJson(double value);
double numberFromJson(const nlohmann::json& j); // throws json's type_error for anything else
std::string numberText(double value);

// A hash of the expanded list (every case's name and settings, in order): equal for two runs
// of the same suite, different when any case differs. 16 hex digits.
std::string caseListHash(const std::vector<SuiteCase>& cases);

} // namespace shadelab::suite
