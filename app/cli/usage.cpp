#include "cli/usage.h"

#include <vector>

#include "core/build_info.h"
#include "core/error.h"
#include "core/suggest.h"
#include "core/text.h"

namespace shadelab::cli {
namespace {

// The commands a person may name (suite worker, which suite run starts, is hidden: no group).
std::vector<std::string> commandNames(const CLI::App& app) {
    std::vector<std::string> names;
    for (const CLI::App* sub :
         app.get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); }))
        names.push_back(sub->get_name());
    return names;
}

std::vector<std::string> optionNames(const CLI::App& command) {
    std::vector<std::string> names;
    for (const CLI::Option* option : command.get_options()) {
        for (const std::string& name : option->get_lnames())
            names.push_back("--" + name);
        for (const std::string& name : option->get_snames())
            names.push_back("-" + name);
    }
    return names;
}

// The command the error happened in: the innermost parsed subcommand ("suite run"), or
// shadelab itself.
const CLI::App* commandInError(const CLI::App& app) {
    const CLI::App* command = &app;
    while (!command->get_subcommands().empty())
        command = command->get_subcommands().front();
    return command;
}

// "suite run": the command's words after "shadelab".
std::string commandPath(const CLI::App& app, const CLI::App* command) {
    std::string path;
    for (; command && command != &app; command = command->get_parent())
        path = command->get_name() + (path.empty() ? "" : " " + path);
    return path;
}

// "'rendr' is not a shadelab command; did you mean 'render'?"
std::string notACommand(const CLI::App& app, const std::string& name) {
    return "'" + printable(name) + "' is not a shadelab command" +
           didYouMean(name, commandNames(app));
}

std::string seeHelp(const CLI::App& app, const CLI::App* command) {
    if (command == &app) return " (see shadelab help)";
    if (command->get_parent() != &app)
        return " (see shadelab help " + commandPath(app, command) + ")";
    return " (see shadelab help " + command->get_name() + ")";
}

// "unknown option '--sizee'; did you mean '--size'?" for the first argument CLI11 could not place.
std::string describeUnplaced(const CLI::App& command, const std::string& argument) {
    if (argument.size() > 1 && argument[0] == '-') {
        const std::string name = argument.substr(0, argument.find('='));
        return "unknown option '" + printable(name) + "'" + didYouMean(name, optionNames(command));
    }
    return "unexpected argument '" + printable(argument) + "'";
}

} // namespace

void applyConventions(CLI::App& app) {
    app.name("shadelab");
    app.set_version_flag("-V,--version", versionLine(),
                         "print shadelab's version (and git commit) and exit");
    // GNU's rule, which scripts that append overrides to a base command line rely on.
    app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
    app.footer(
        "Run 'shadelab help COMMAND' (or 'shadelab COMMAND --help') for a command's options.");
}

std::string describeParseError(const CLI::App& app, const CLI::ParseError& error) {
    const CLI::App* command = commandInError(app);
    const std::string prefix = command == &app ? "" : commandPath(app, command) + ": ";
    const std::vector<std::string> unplaced = command->remaining();
    // A command of commands (suite) given none, or a word that is none of them.
    if (command != &app && !commandNames(*command).empty() &&
        dynamic_cast<const CLI::RequiredError*>(&error)) {
        if (!unplaced.empty() && !unplaced.front().starts_with('-'))
            return prefix + "'" + printable(unplaced.front()) + "' is not a " +
                   commandPath(app, command) + " command" +
                   didYouMean(unplaced.front(), commandNames(*command)) + seeHelp(app, command);
        return prefix + "name a command: " + joinChoices(commandNames(*command)) +
               seeHelp(app, command);
    }
    if (command == &app && dynamic_cast<const CLI::RequiredError*>(&error)) {
        // No subcommand: a typo of one, an option shadelab itself does not have, or nothing.
        if (!unplaced.empty() && unplaced.front().starts_with('-'))
            return describeUnplaced(app, unplaced.front()) + seeHelp(app, command);
        if (!unplaced.empty()) return notACommand(app, unplaced.front()) + seeHelp(app, command);
        return "name a command: " + joinChoices(commandNames(app)) + seeHelp(app, command);
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&error) && !unplaced.empty())
        return prefix + describeUnplaced(*command, unplaced.front()) + seeHelp(app, command);
    return prefix + printable(error.what()) + seeHelp(app, command);
}

std::string helpText(const CLI::App& app, const std::string& command) {
    if (command.empty())
        return app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
    // "suite run": a command, then one of its commands.
    const std::string first = command.substr(0, command.find(' '));
    const std::string rest =
        command.find(' ') == std::string::npos ? "" : command.substr(command.find(' ') + 1);
    for (const CLI::App* sub :
         app.get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); })) {
        if (sub->get_name() != first) continue;
        if (rest.empty()) return sub->help(app.get_name());
        for (const CLI::App* child :
             sub->get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); }))
            if (child->get_name() == rest) return child->help(app.get_name() + " " + first);
        throw Error("help: '{}' is not a {} command{} (see shadelab help {})", printable(rest),
                    first, didYouMean(rest, commandNames(*sub)), first);
    }
    throw Error("help: {} (see shadelab help)", notACommand(app, first));
}

} // namespace shadelab::cli
