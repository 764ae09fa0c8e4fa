// shadelab: flat, Gouraud and Phong shading of glTF models on Mesa, measured and tested.
#include <iostream>
#include <new>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/usage.h"
#include "core/atomic_write.h"
#include "core/error.h"
#include "core/text.h"

int main(int argc, char** argv) {
    using namespace shadelab::cli;
    // Before anything writes (Mesa's shader cache does, before shadelab): a file-size limit is
    // an error to report, not a death (core/atomic_write.h).
    shadelab::ignoreFileSizeSignal();
    CLI::App app{"shadelab: the lecture's flat, Gouraud and Phong shading, rendered on Mesa "
                 "(EGL or OSMesa)"};
    const std::vector<Command> commands = addCommandLine(app);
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
