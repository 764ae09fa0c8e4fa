#include "cli/completion.h"

#include <algorithm>

#include "core/build_info.h"

namespace shadelab::cli {
namespace {

// oneOf's names, from the type name its validator gives help: "TEXT:{flat,gouraud,phong}".
std::vector<std::string> bracedChoices(const std::string& typeName) {
    const std::size_t open = typeName.find('{');
    const std::size_t close = typeName.find('}', open);
    std::vector<std::string> choices;
    if (open == std::string::npos || close == std::string::npos) return choices;
    const std::string list = typeName.substr(open + 1, close - open - 1);
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t comma = std::min(list.find(',', start), list.size());
        if (comma > start) choices.push_back(list.substr(start, comma - start));
        start = comma + 1;
    }
    return choices;
}

// The help's first clause, on one line: "output PNG" of "output PNG; with --mode all, ...". A
// "; " inside parentheses does not end it.
std::string firstClause(const std::string& description) {
    int depth = 0;
    std::size_t end = 0;
    for (; end < description.size(); ++end) {
        const char c = description[end];
        if (c == '(')
            ++depth;
        else if (c == ')' && depth > 0)
            --depth;
        else if (c == ';' && depth == 0 && end + 1 < description.size() &&
                 description[end + 1] == ' ')
            break;
    }
    std::string clause = description.substr(0, end);
    std::replace(clause.begin(), clause.end(), '\n', ' ');
    return clause;
}

OptionSpec describeOption(const CLI::Option& option, const std::string& commandName) {
    OptionSpec spec;
    spec.description = firstClause(option.get_description());
    if (option.nonpositional()) {
        for (const std::string& name : option.get_snames())
            spec.names.push_back("-" + name);
        for (const std::string& name : option.get_lnames())
            spec.names.push_back("--" + name);
    } else {
        spec.names.push_back(option.get_name());
    }
    const std::string typeName = option.get_type_name();
    spec.choices = bracedChoices(typeName);
    if (option.get_expected_max() == 0)
        spec.value = ValueKind::None;
    else if (!spec.choices.empty())
        spec.value = ValueKind::Choice;
    else if (typeName.starts_with("FILE"))
        spec.value = ValueKind::File;
    else if (typeName.starts_with("DIR"))
        spec.value = ValueKind::Folder;
    // help's COMMAND takes any word (a wrong one gets a suggestion), but only a command is right.
    else if (commandName == "help" && !option.nonpositional())
        spec.value = ValueKind::CommandName;
    else
        spec.value = ValueKind::Other;
    return spec;
}

CommandSpec describeCommand(const CLI::App& command, const std::string& name) {
    CommandSpec spec;
    spec.name = name;
    spec.description = firstClause(command.get_description());
    for (const CLI::Option* option : command.get_options()) {
        OptionSpec described = describeOption(*option, name);
        (option->nonpositional() ? spec.options : spec.positionals).push_back(std::move(described));
    }
    return spec;
}

std::string joined(const std::vector<std::string>& words, const std::string& separator = " ") {
    std::string text;
    for (const std::string& word : words)
        text += (text.empty() ? "" : separator) + word;
    return text;
}

// A command of a command ("suite run") is named with its parent's name in front.
bool isNested(const CommandSpec& command) { return command.name.find(' ') != std::string::npos; }

// shadelab's own commands (not "suite run").
std::vector<std::string> commandNames(const std::vector<CommandSpec>& commands) {
    std::vector<std::string> names;
    for (const CommandSpec& command : commands)
        if (!command.name.empty() && !isNested(command)) names.push_back(command.name);
    return names;
}

// The commands of `parent` ("run", "list" of "suite").
std::vector<const CommandSpec*> childrenOf(const std::string& parent,
                                           const std::vector<CommandSpec>& commands) {
    std::vector<const CommandSpec*> children;
    for (const CommandSpec& command : commands)
        if (command.name.starts_with(parent + " ")) children.push_back(&command);
    return children;
}

std::vector<std::string> optionNames(const CommandSpec& command) {
    std::vector<std::string> names;
    for (const OptionSpec& option : command.options)
        names.insert(names.end(), option.names.begin(), option.names.end());
    return names;
}

// --- bash ---------------------------------------------------------------------------------

// What bash offers for a value of `kind`, as the body of a case branch.
std::string bashValues(ValueKind kind, const std::vector<std::string>& choices,
                       const std::vector<CommandSpec>& commands) {
    switch (kind) {
    case ValueKind::Choice:
        return "COMPREPLY=($(compgen -W \"" + joined(choices) + "\" -- \"$cur\"))";
    case ValueKind::CommandName:
        return "COMPREPLY=($(compgen -W \"" + joined(commandNames(commands)) + "\" -- \"$cur\"))";
    case ValueKind::File:
        return "_shadelab_paths -f \"$cur\"";
    case ValueKind::Folder:
        return "_shadelab_paths -d \"$cur\"";
    case ValueKind::Other:
    case ValueKind::None:
        break;
    }
    return ":"; // a number, a size, a vector: the user types it
}

// A command's name as a case pattern: "suite run" quoted, for its space.
std::string bashWord(const std::string& command) {
    return command.find(' ') == std::string::npos ? command : "\"" + command + "\"";
}

// "-o|--output" as a case pattern, each name prefixed by "COMMAND:".
std::string bashPattern(const std::string& command, const std::vector<std::string>& names) {
    std::string pattern;
    for (const std::string& name : names)
        pattern += (pattern.empty() ? "" : "|") + bashWord(command) + ":" + name;
    return pattern;
}

// --- zsh ----------------------------------------------------------------------------------

// Text inside a single-quoted zsh word, and inside _arguments' [description].
std::string zshQuoted(const std::string& text) {
    std::string quoted;
    for (const char c : text) {
        if (c == '\'')
            quoted += "'\\''";
        else if (c == '[')
            quoted += '(';
        else if (c == ']')
            quoted += ')';
        else if (c == '\\')
            quoted += '/';
        else
            quoted += c;
    }
    return quoted;
}

std::string zshAction(ValueKind kind, const std::vector<std::string>& choices,
                      const std::vector<CommandSpec>& commands) {
    switch (kind) {
    case ValueKind::Choice:
        return "(" + joined(choices) + ")";
    case ValueKind::CommandName:
        return "(" + joined(commandNames(commands)) + ")";
    case ValueKind::File:
        return "_files";
    case ValueKind::Folder:
        return "_files -/";
    case ValueKind::Other:
        return " "; // nothing to offer: zsh shows the message only
    case ValueKind::None:
        break;
    }
    return " ";
}

// One _arguments spec: '(-o --output)'{-o+,--output=}'[output PNG]:value:_files'.
std::string zshOptionSpec(const OptionSpec& option, const std::vector<CommandSpec>& commands) {
    const bool takesValue = option.value != ValueKind::None;
    std::vector<std::string> forms;
    for (const std::string& name : option.names)
        forms.push_back(name + (takesValue ? (name.starts_with("--") ? "=" : "+") : ""));
    std::string spec;
    if (forms.size() > 1)
        spec = "'(" + joined(option.names) + ")'{" + joined(forms, ",") + "}'";
    else
        spec = "'" + forms.front();
    spec += "[" + zshQuoted(option.description) + "]";
    if (takesValue)
        spec += ":value:" + zshQuoted(zshAction(option.value, option.choices, commands));
    return spec + "'";
}

} // namespace

std::vector<CommandSpec> describeCommandLine(const CLI::App& app) {
    std::vector<CommandSpec> commands{describeCommand(app, "")};
    // CLI11 hides a command whose group is empty (suite worker, started by suite run only).
    const auto visible = [](const CLI::App* sub) { return !sub->get_group().empty(); };
    for (const CLI::App* sub : app.get_subcommands(visible)) {
        commands.push_back(describeCommand(*sub, sub->get_name()));
        const std::vector<const CLI::App*> children = sub->get_subcommands(visible);
        if (children.empty()) continue;
        OptionSpec which{.names = {"COMMAND"},
                         .description = "a " + sub->get_name() + " command",
                         .value = ValueKind::Choice,
                         .choices = {}};
        for (const CLI::App* child : children)
            which.choices.push_back(child->get_name());
        commands.back().positionals.insert(commands.back().positionals.begin(), which);
        for (const CLI::App* child : children)
            commands.push_back(describeCommand(*child, sub->get_name() + " " + child->get_name()));
    }
    return commands;
}

namespace {

// The commands that have commands of their own ("suite") as a case pattern; no parent: a
// pattern that matches no command word.
std::string bashNestingPattern(const std::vector<CommandSpec>& commands) {
    std::vector<std::string> parents;
    for (const CommandSpec& command : commands)
        if (!command.name.empty() && !isNested(command) &&
            !childrenOf(command.name, commands).empty())
            parents.push_back(command.name);
    return parents.empty() ? "\"\"" : joined(parents, "|");
}

// The script up to the case of option values: the path helper, and the loop that finds the
// command.
std::string bashPreamble(const std::string& nestingPattern) {
    return "# bash completion for shadelab, written by `shadelab completion bash` from its own "
           "command line\n"
           "# (" +
           versionLine() +
           ").\n\n"
           "_shadelab_paths() { # $1: -f (files) or -d (folders); $2: the word so far\n"
           "    compopt -o filenames 2>/dev/null\n"
           "    local IFS=$'\\n'\n"
           "    COMPREPLY=($(compgen \"$1\" -- \"$2\"))\n"
           "}\n\n"
           "_shadelab() {\n"
           "    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} command=\"\" "
           "i\n"
           "    # --option=value: bash splits the word at '=' (COMP_WORDBREAKS).\n"
           "    if [[ $cur == = ]]; then\n"
           "        cur=\"\"\n"
           "    elif [[ $prev == = && $COMP_CWORD -ge 2 ]]; then\n"
           "        prev=${COMP_WORDS[COMP_CWORD-2]}\n"
           "    fi\n"
           "    # The command: the first word that is not one of shadelab's own flags; a command\n"
           "    # that has commands of its own (suite) takes the next such word too (\"suite "
           "run\").\n"
           "    for ((i = 1; i < COMP_CWORD; i++)); do\n"
           "        [[ ${COMP_WORDS[i]} == -* ]] && continue\n"
           "        if [[ -z $command ]]; then\n"
           "            command=${COMP_WORDS[i]}\n"
           "            case $command in\n"
           "                " +
           nestingPattern +
           ") continue ;;\n"
           "            esac\n"
           "        else\n"
           "            command=\"$command ${COMP_WORDS[i]}\"\n"
           "        fi\n"
           "        break\n"
           "    done\n";
}

// The case branches of an option's value: what each option offers, the typed ones of a command
// in one branch.
std::string bashValueBranches(const std::vector<CommandSpec>& commands) {
    std::string branches;
    for (const CommandSpec& command : commands) {
        std::vector<std::string> typed; // values with nothing to offer, in one branch
        for (const OptionSpec& option : command.options) {
            if (option.value == ValueKind::Other)
                typed.push_back(bashPattern(command.name, option.names));
            else if (option.value != ValueKind::None)
                branches += "        " + bashPattern(command.name, option.names) + ") " +
                            bashValues(option.value, option.choices, commands) + "; return ;;\n";
        }
        if (!typed.empty())
            branches += "        " + joined(typed, "|") + ") return ;; # typed, not chosen\n";
    }
    return branches;
}

// The case branches of a word starting with '-': each command's option names.
std::string bashOptionBranches(const std::vector<CommandSpec>& commands) {
    std::string branches;
    for (const CommandSpec& command : commands)
        branches += "            \"" + command.name + "\") COMPREPLY=($(compgen -W \"" +
                    joined(optionNames(command)) + "\" -- \"$cur\")) ;;\n";
    return branches;
}

// The case branches of any other word: the command names, or a command's first positional.
std::string bashPositionalBranches(const std::vector<CommandSpec>& commands) {
    std::string branches = "        \"\") COMPREPLY=($(compgen -W \"" +
                           joined(commandNames(commands)) + "\" -- \"$cur\")) ;;\n";
    for (const CommandSpec& command : commands) {
        if (command.name.empty() || command.positionals.empty()) continue;
        const OptionSpec& first = command.positionals.front();
        branches += "        " + bashWord(command.name) + ") " +
                    bashValues(first.value, first.choices, commands) + " ;;\n";
    }
    return branches;
}

} // namespace

std::string bashCompletion(const std::vector<CommandSpec>& commands) {
    return bashPreamble(bashNestingPattern(commands)) +
           "    # The value of the option before the word.\n"
           "    case $command:$prev in\n" +
           bashValueBranches(commands) +
           "    esac\n"
           "    if [[ $cur == -* ]]; then\n"
           "        case $command in\n" +
           bashOptionBranches(commands) +
           "        esac\n"
           "        return\n"
           "    fi\n"
           "    case $command in\n" +
           bashPositionalBranches(commands) +
           "    esac\n"
           "}\n\n"
           "complete -F _shadelab shadelab\n";
}

namespace {

// The script up to the case of its state: shadelab's own options, then a command.
std::string zshPreamble(const std::vector<CommandSpec>& commands) {
    std::string script = "#compdef shadelab\n"
                         "# zsh completion for shadelab, written by `shadelab completion zsh` from "
                         "its own command line\n"
                         "# (" +
                         versionLine() +
                         ").\n\n"
                         "_shadelab() {\n"
                         "    local curcontext=$curcontext state line ret=1\n"
                         "    typeset -A opt_args\n"
                         "    _arguments -C \\\n";
    for (const OptionSpec& option : commands.front().options)
        script += "        " + zshOptionSpec(option, commands) + " \\\n";
    return script + "        '1:command:->command' \\\n"
                    "        '*::argument:->argument' && ret=0\n";
}

// The command names with their descriptions, for _describe.
std::string zshCommandList(const std::vector<CommandSpec>& commands) {
    std::string list;
    for (const CommandSpec& command : commands)
        if (!command.name.empty() && !isNested(command))
            list += "            '" + command.name + ":" + zshQuoted(command.description) + "'\n";
    return list;
}

// One command's _arguments, its lines indented by `indent`.
std::string zshArguments(const CommandSpec& command, const std::string& indent,
                         const std::vector<CommandSpec>& commands) {
    std::string text = indent + "_arguments \\\n";
    for (const OptionSpec& option : command.options)
        text += indent + "    " + zshOptionSpec(option, commands) + " \\\n";
    int index = 1;
    for (const OptionSpec& positional : command.positionals)
        text += indent + "    '" + std::to_string(index++) + ":" +
                zshQuoted(positional.names.front()) + ":" +
                zshQuoted(zshAction(positional.value, positional.choices, commands)) + "' \\\n";
    return text + indent + "    && ret=0\n";
}

// suite run ...: the command's command first, then its own arguments.
std::string zshNestedBranch(const CommandSpec& command,
                            const std::vector<const CommandSpec*>& children,
                            const std::vector<CommandSpec>& commands) {
    std::string script = "            if (( CURRENT == 2 )); then\n"
                         "                local -a subcommands=(\n";
    for (const CommandSpec* child : children)
        script += "                    '" + child->name.substr(command.name.size() + 1) + ":" +
                  zshQuoted(child->description) + "'\n";
    script += "                )\n"
              "                _describe -t commands '" +
              command.name +
              " command' subcommands && ret=0\n"
              "            else\n"
              "                case $words[2] in\n";
    for (const CommandSpec* child : children) {
        script += "                " + child->name.substr(command.name.size() + 1) +
                  ")\n"
                  "                    shift words\n"
                  "                    (( CURRENT-- ))\n"
                  "                    curcontext=${curcontext%:*}-" +
                  child->name.substr(command.name.size() + 1) + ":\n" +
                  zshArguments(*child, "                    ", commands) +
                  "                    ;;\n";
    }
    return script + "                esac\n"
                    "            fi\n"
                    "            ;;\n";
}

// The case branch of each of shadelab's commands: its arguments, or its commands'.
std::string zshCommandBranches(const std::vector<CommandSpec>& commands) {
    std::string branches;
    for (const CommandSpec& command : commands) {
        if (command.name.empty() || isNested(command)) continue;
        branches += "        " + command.name + ")\n";
        const std::vector<const CommandSpec*> children = childrenOf(command.name, commands);
        if (children.empty())
            branches += zshArguments(command, "            ", commands) + "            ;;\n";
        else
            branches += zshNestedBranch(command, children, commands);
    }
    return branches;
}

} // namespace

std::string zshCompletion(const std::vector<CommandSpec>& commands) {
    return zshPreamble(commands) +
           "    case $state in\n"
           "    command)\n"
           "        local -a commands=(\n" +
           zshCommandList(commands) +
           "        )\n"
           "        _describe -t commands 'shadelab command' commands && ret=0\n"
           "        ;;\n"
           "    argument)\n"
           "        curcontext=${curcontext%:*:*}:shadelab-$words[1]:\n"
           "        case $words[1] in\n" +
           zshCommandBranches(commands) +
           "        esac\n"
           "        ;;\n"
           "    esac\n"
           "    return ret\n"
           "}\n\n"
           "_shadelab \"$@\"\n";
}

} // namespace shadelab::cli
