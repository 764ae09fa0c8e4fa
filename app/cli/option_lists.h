#pragma once
// Options that take one of a few names (--mode, --backend, --normals ...): a CLI11 validator
// whose refusal lists the names and suggests the nearest, in the one wording every command uses;
// and the lists of them (--backends, --scenes ...).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace shadelab::cli {

// Accepts exactly one of `names`; help shows them as {a,b,c}. A refusal reads
// "--mode: 'phnog' is not one of flat, gouraud, phong, all or auto; did you mean 'phong'?" (core's
// notOneOf, which render::parseBackendName words its refusal with too).
CLI::Validator oneOf(std::vector<std::string> names);

// A comma-separated list option's items, empty ones dropped: "egl,,osmesa" -> {egl, osmesa}.
std::vector<std::string> splitList(const std::string& text);

} // namespace shadelab::cli
