#include "cli/command_line.h"

#include <iostream>
#include <memory>
#include <string>

#include "cli/completion.h"
#include "cli/option_lists.h"
#include "cli/usage.h"

namespace shadelab::cli {
namespace {

// shadelab help [COMMAND]: the help of shadelab or of one command, as git and cargo have it.
Command addHelpCommand(CLI::App& app) {
    auto command = std::make_shared<std::vector<std::string>>();
    CLI::App* sub = app.add_subcommand("help", "print the help of shadelab, or of COMMAND");
    // Words, for a command's command: help suite run.
    sub->add_option("COMMAND", *command, "a shadelab command")
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
    return [command, sub, &app]() {
        if (!sub->parsed()) return -1;
        std::string words;
        for (const std::string& word : *command)
            words += (words.empty() ? "" : " ") + word;
        std::cout << helpText(app, words);
        return kExitOk;
    };
}

// shadelab completion bash|zsh: the completion script, as gh, kubectl and rustup print theirs.
Command addCompletionCommand(CLI::App& app) {
    auto shell = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand(
        "completion",
        "print the bash or zsh completion script (installed by cmake --install and the .deb)");
    sub->add_option("SHELL", *shell, "bash or zsh")->required()->check(oneOf({"bash", "zsh"}));
    sub->footer("Try it in this shell: source <(shadelab completion bash)");
    return [shell, sub, &app]() {
        if (!sub->parsed()) return -1;
        const std::vector<CommandSpec> commands = describeCommandLine(app);
        std::cout << (*shell == "bash" ? bashCompletion(commands) : zshCompletion(commands));
        return kExitOk;
    };
}

} // namespace

std::vector<Command> addCommandLine(CLI::App& app) {
    applyConventions(app);
    app.require_subcommand(1);
    return {addRenderCommand(app),    addCompareCommand(app), addDiffCommand(app),
            addViewCommand(app),      addBenchCommand(app),   addCalibrateCommand(app),
            addSuiteCommand(app),     addInfoCommand(app),    addHelpCommand(app),
            addCompletionCommand(app)};
}

} // namespace shadelab::cli
