#pragma once
// A suite file (TOML, or JSON with the same keys) and its expansion into cases
// (docs/suite.md, "The suite file"):
//
//   name = "shipped"
//   goldens = "goldens"                 # folder of stored images, relative to this file
//   [defaults]                          # what every model gets unless it says otherwise
//   modes = ["flat", "gouraud", "phong"]
//   backends = ["egl"]
//   against = "cpu"                     # a backend, or "golden"
//   sizes = ["96x72"]
//   cameras = ["default"]
//   thresholds = { fail = "1.5/255", failpercent = 0.05 }
//   [cameras.side]                      # a named camera
//   view_direction = [1.0, 0.3, 0.2]    # or eye, target, up, fov, gltf_camera
//   [[models]]
//   path = "../assets/*.gltf"           # a path or a glob, relative to this file
//   [[models]]
//   procedural = "teapot:6"
//   sizes = ["160x120"]                 # a per-model override
//
// Cases expand in file order: each model (a glob's files sorted), then its modes, backends,
// sizes and cameras in their listed order.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "suite/suite_case.h"

namespace shadelab::suite {

struct Suite {
    std::string name;              // the file's `name`, or its stem
    std::filesystem::path file;    // the suite file, absolute
    std::filesystem::path goldens; // where golden images live, absolute
    std::vector<SuiteCase> cases;
    std::string hash; // caseListHash(cases)

    // goldens/teapot/phong/egl/96x72/default.png
    std::filesystem::path goldenFor(const SuiteCase& c) const;
};

// Reads and expands a suite file: .toml through toml++, .json through nlohmann/json. Throws
// Error "FILE: where: what is wrong" for anything it cannot use (an unknown key with a
// suggestion, a glob matching no file, a repeated or clashing name).
Suite loadSuite(const std::filesystem::path& file);

// The expansion of an already parsed document, as if read from `file` (for the tests).
Suite expandSuite(const nlohmann::json& document, const std::filesystem::path& file);

} // namespace shadelab::suite
