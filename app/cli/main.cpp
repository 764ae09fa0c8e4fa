// shadelab: flat, Gouraud and Phong shading of glTF models on Mesa, measured and tested.
#include <iostream>
#include <memory>
#include <new>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/usage.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/text.h"

namespace {

// shadelab help [COMMAND]: the help of shadelab or of one command, as git and cargo have it.
shadelab::cli::Command addHelpCommand(CLI::App& app) {
    auto command = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand("help", "print the help of shadelab, or of COMMAND");
    sub->add_option("COMMAND", *command, "a shadelab command");
    return [command, sub, &app]() {
        if (!sub->parsed()) return -1;
        std::cout << shadelab::cli::helpText(app, *command);
        return shadelab::cli::kExitOk;
    };
}

} // namespace

int main(int argc, char** argv) {
    using namespace shadelab::cli;
    // Before anything writes (Mesa's shader cache does, before shadelab): a file-size limit is
    // an error to report, not a death (core/atomic_write.h).
    shadelab::ignoreFileSizeSignal();
    CLI::App app{"shadelab: the lecture's flat, Gouraud and Phong shading, rendered on Mesa "
                 "(EGL or OSMesa)"};
    applyConventions(app);
    app.require_subcommand(1);
    const std::vector<Command> commands = {addRenderCommand(app), addCompareCommand(app), addDiffCommand(app),
                                           addViewCommand(app),   addBenchCommand(app),   addInfoCommand(app),
                                           addHelpCommand(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version (of shadelab or of a subcommand) come here too, with exit code 0.
        if (e.get_exit_code() == 0) return app.exit(e);
        std::cerr << "shadelab: " << describeParseError(app, e) << '\n';
        return kExitError;
    }
    try {
        for (const Command& command : commands)
            if (const int code = command(); code >= 0) return code;
        return kExitError;
    } catch (const shadelab::Error& e) {
        // Messages quote files (URIs, names): printed escaped, one line each, whatever they hold.
        std::cerr << "shadelab: " << shadelab::printable(e.what()) << '\n';
        return kExitError;
    } catch (const std::bad_alloc&) {
        // The budgets (docs/hostile.md) keep every input within a stated bound; past them the
        // machine itself is short of memory (or a ulimit -v is in force).
        std::cerr << "shadelab: out of memory: this machine (or its ulimit -v) cannot hold what "
                     "the command asked for\n";
        return kExitError;
    } catch (const std::exception& e) {
        std::cerr << "shadelab: internal error: " << shadelab::printable(e.what()) << '\n';
        return kExitError;
    }
}
