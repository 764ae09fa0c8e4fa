#pragma once
// shadelab's whole command line, as main() parses it and as the completion scripts and the
// tests see it: the conventions (usage.h), then every command in the order help lists them.
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"

namespace shadelab::cli {

// Applies the conventions to `app` and adds every command; returns their run functions, each
// returning its exit code, or -1 when its command was not the one parsed.
std::vector<Command> addCommandLine(CLI::App& app);

} // namespace shadelab::cli
