#pragma once
// The orderings `shadelab bench` must show (issue 6), as functions over its bench.json rows
// that return what breaks them, so the tests can show each check fails on doctored results.
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace shadelab::bench_checks {

using Json = nlohmann::json;

// The cells of one scene that differ only in mode and tessellation: backend, precision,
// size, interpolation, light count.
using Group = std::tuple<std::string, std::string, long long, long long, std::string, long long>;

inline Group groupOf(const Json& row) {
    return {row.at("backend").get<std::string>(),       row.at("precision").get<std::string>(),
            row.at("width").get<long long>(),           row.at("height").get<long long>(),
            row.at("interpolation").get<std::string>(), row.at("lights").get<long long>()};
}

inline std::string describe(const Group& g) {
    return fmt::format("{} {} {}x{} {} {} light(s)", std::get<0>(g), std::get<1>(g), std::get<2>(g),
                       std::get<3>(g), std::get<4>(g), std::get<5>(g));
}

// rmse[group][mode][tessellation] for one scene (and precision, if given).
using ErrorTable = std::map<Group, std::map<std::string, std::map<long long, double>>>;

inline ErrorTable errorTable(const Json& rows, const std::string& scene,
                             const std::string& column = "rmse") {
    ErrorTable table;
    for (const Json& row : rows)
        if (row.at("scene") == scene)
            table[groupOf(row)][row.at("mode").get<std::string>()]
                 [row.at("tessellation").get<long long>()] = row.at(column).get<double>();
    return table;
}

// At equal tessellation: phong < gouraud < flat, for every group whose precision is `precision`.
inline std::vector<std::string> modeOrderingViolations(const Json& rows, const std::string& scene,
                                                       const std::string& precision) {
    std::vector<std::string> violations;
    for (const auto& [group, modes] : errorTable(rows, scene)) {
        if (std::get<1>(group) != precision) continue;
        if (!modes.count("flat") || !modes.count("gouraud") || !modes.count("phong")) continue;
        for (const auto& [t, phong] : modes.at("phong")) {
            const double gouraud = modes.at("gouraud").at(t), flat = modes.at("flat").at(t);
            if (!(phong < gouraud && gouraud < flat))
                violations.push_back(
                    fmt::format("{} {} {} at {}: phong {:.3f}, gouraud {:.3f}, flat {:.3f}", scene,
                                describe(group), precision, t, phong, gouraud, flat));
        }
    }
    return violations;
}

// Error falls as tessellation rises, for every mode of every group.
inline std::vector<std::string> tessellationViolations(const Json& rows, const std::string& scene,
                                                       const std::string& precision) {
    std::vector<std::string> violations;
    for (const auto& [group, modes] : errorTable(rows, scene)) {
        if (std::get<1>(group) != precision) continue;
        for (const auto& [mode, byTessellation] : modes) {
            double previous = 0.0;
            long long previousT = 0;
            for (const auto& [t, rmse] : byTessellation) {
                if (previousT != 0 && !(rmse < previous))
                    violations.push_back(
                        fmt::format("{} {} {}: rmse {:.3f} at {} is not below {:.3f} at {}", scene,
                                    describe(group), mode, rmse, t, previous, previousT));
                previous = rmse;
                previousT = t;
            }
        }
    }
    return violations;
}

} // namespace shadelab::bench_checks
