#pragma once
// shadelab's subcommands, one file each. Each registers its options on the CLI11 app and
// returns the function that runs it; the function returns the process exit code.
#include <functional>

#include <CLI/CLI.hpp>

namespace shadelab::cli {

using Command = std::function<int()>;

// Exit codes shared by every subcommand.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1; // ran, but the result failed a check (compare, diff)
inline constexpr int kExitError = 2;  // bad option, bad input, backend could not start

Command addRenderCommand(CLI::App& app);
Command addDiffCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addViewCommand(CLI::App& app);  // the interactive window (app/viewer/)
Command addBenchCommand(CLI::App& app); // the speed-for-accuracy matrix (app/bench/)
Command
addCalibrateCommand(CLI::App& app);     // --mode auto's cost model fitted here (bench/calibrate.h)
Command addInfoCommand(CLI::App& app);  // the backends, their drivers, the libraries
Command addSuiteCommand(CLI::App& app); // pixel-diff runs over a corpus (app/suite/)

} // namespace shadelab::cli
