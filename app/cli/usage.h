#pragma once
// The command line's conventions, shared by every command: the program is "shadelab" whatever
// argv[0] says, -V/--version, `shadelab help [COMMAND]`, the last of a repeated option wins,
// and a parse error is one line that names the command, suggests what was probably meant, and
// points at that command's help.
#include <string>

#include <CLI/CLI.hpp>

namespace shadelab::cli {

// Names the app "shadelab", adds -V/--version, makes the last of a repeated option win for
// every option added after this call (a flag given twice is still just on). Call first.
void applyConventions(CLI::App& app);

// The one line to print for a parse error, without the "shadelab: " prefix, e.g.
// "render: unknown option '--sizee'; did you mean '--size'? (see shadelab help render)".
std::string describeParseError(const CLI::App& app, const CLI::ParseError& error);

// The help of `command` ("" for shadelab's own), as --help prints it. Throws CLI::ParseError's
// kind of message as Error for a command that does not exist, with a suggestion.
std::string helpText(const CLI::App& app, const std::string& command);

} // namespace shadelab::cli
