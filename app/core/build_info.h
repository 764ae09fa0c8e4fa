#pragma once
// What this binary is: the project's version and the git commit it was built from
// (cmake/BuildInfo.cmake writes their definitions at every build).
#include <string>

namespace shadelab {

const char* shadelabVersion(); // "0.1.0", CMakeLists.txt's project(VERSION)
const char* shadelabCommit();  // "20e6b2e1a2b3", with ", modified" for uncommitted changes; ""
                               // outside a checkout

// "shadelab 0.1.0 (git 20e6b2e1a2b3)", or "shadelab 0.1.0" outside a checkout.
inline std::string versionLine() {
    const std::string commit = shadelabCommit();
    return std::string("shadelab ") + shadelabVersion() +
           (commit.empty() ? "" : " (git " + commit + ")");
}

} // namespace shadelab
