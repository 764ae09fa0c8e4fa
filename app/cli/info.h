#pragma once
// What `shadelab info` reports, as one JSON object (its --json; the text form prints the same):
// shadelab {version, commit}; backends {egl, osmesa, cpu, exact: built_in, available, problem
// or facts (GL_VENDOR, GL_RENDERER, ..., EGL_VERSION) or description}; shader_cache {enabled,
// from, path, exists, files, bytes}; shaders; libraries {name: version}. Starts (and stops)
// each GPU backend to ask its driver.
#include <nlohmann/json.hpp>

namespace shadelab::cli {

nlohmann::ordered_json systemInfo();

} // namespace shadelab::cli
