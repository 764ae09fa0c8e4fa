#pragma once
// Shell completion scripts written from the command line's own definition (every command, its
// options, the names an option accepts), so that they cannot fall behind it: `shadelab
// completion bash|zsh` prints them, and the build installs them (cmake/Install.cmake).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace shadelab::cli {

// What follows an option or fills a positional.
enum class ValueKind {
    None,        // a flag
    Choice,      // one of `choices` (oneOf's {a,b,c})
    File,        // a path (type name FILE)
    Folder,      // a folder (type name DIR)
    CommandName, // a shadelab command's name (help COMMAND)
    Other        // a number, a size, a vector: nothing to offer
};

struct OptionSpec {
    std::vector<std::string> names; // "-o", "--output"; a positional's own name ("MODEL")
    std::string description;        // its help's first clause
    ValueKind value = ValueKind::None;
    std::vector<std::string> choices;
};

struct CommandSpec {
    std::string name; // "" for shadelab itself
    std::string description;
    std::vector<OptionSpec> options;
    std::vector<OptionSpec> positionals; // in order
};

// shadelab itself first, then its commands in the order they were added.
std::vector<CommandSpec> describeCommandLine(const CLI::App& app);

std::string bashCompletion(const std::vector<CommandSpec>& commands);
std::string zshCompletion(const std::vector<CommandSpec>& commands);

} // namespace shadelab::cli
