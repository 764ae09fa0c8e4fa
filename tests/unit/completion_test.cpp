// The completion scripts (app/cli/completion.h) are written from the command line itself: every
// command and option is in them, each value is completed by its kind (a choice, a file, a
// folder, nothing), and a change to an option shows in them without anyone editing a script.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/completion.h"

namespace shadelab::cli {
namespace {

struct Described {
    CLI::App app{"shadelab"};
    std::vector<Command> commands = addCommandLine(app);
    std::vector<CommandSpec> specs = describeCommandLine(app);

    const CommandSpec& command(const std::string& name) const {
        const auto found = std::find_if(specs.begin(), specs.end(),
                                        [&](const CommandSpec& c) { return c.name == name; });
        if (found == specs.end()) throw std::runtime_error("no command " + name);
        return *found;
    }
    const OptionSpec& option(const std::string& commandName, const std::string& optionName) const {
        const CommandSpec& c = command(commandName);
        for (const OptionSpec& o : c.options)
            if (std::find(o.names.begin(), o.names.end(), optionName) != o.names.end()) return o;
        throw std::runtime_error("no option " + optionName + " in " + commandName);
    }
};

TEST(Completion, DescribesEveryCommandAndOptionOfTheCommandLine) {
    const Described cli;
    ASSERT_EQ(cli.specs.front().name, ""); // shadelab's own options first
    std::vector<std::string> names;
    for (const CommandSpec& c : cli.specs)
        names.push_back(c.name);
    // A command's commands follow it, named with it ("suite run"); suite worker, which only
    // suite run starts, is left out.
    EXPECT_EQ(names, (std::vector<std::string>{"", "render", "compare", "diff", "view", "bench",
                                               "calibrate", "suite", "suite run", "suite list",
                                               "suite merge", "suite junit", "suite report",
                                               "suite determinism", "info", "help", "completion"}));
    // Every option CLI11 knows, for every command, by every name.
    const auto check = [&](const CLI::App* command, const std::string& name) {
        for (const CLI::Option* option :
             command->get_options([](const CLI::Option* o) { return o->nonpositional(); }))
            for (const std::string& longName : option->get_lnames())
                EXPECT_NO_THROW(cli.option(name, "--" + longName)) << name << " --" << longName;
    };
    for (const CLI::App* sub : cli.app.get_subcommands([](const CLI::App*) { return true; })) {
        check(sub, sub->get_name());
        for (const CLI::App* child :
             sub->get_subcommands([](const CLI::App* c) { return !c->get_group().empty(); }))
            check(child, sub->get_name() + " " + child->get_name());
    }
    // suite's first word is one of its commands.
    EXPECT_EQ(cli.command("suite").positionals.front().choices,
              (std::vector<std::string>{"run", "list", "merge", "junit", "report", "determinism"}));
}

TEST(Completion, CompletesEachValueByItsKind) {
    const Described cli;
    const OptionSpec& mode = cli.option("render", "--mode");
    EXPECT_EQ(mode.value, ValueKind::Choice);
    EXPECT_EQ(mode.choices, (std::vector<std::string>{"flat", "gouraud", "phong", "all", "auto"}));
    EXPECT_EQ(cli.option("view", "--mode").choices,
              (std::vector<std::string>{"flat", "gouraud", "phong", "auto"}));
    EXPECT_EQ(cli.option("render", "-o").value, ValueKind::File);
    EXPECT_EQ(cli.option("render", "--output").names, (std::vector<std::string>{"-o", "--output"}));
    EXPECT_EQ(cli.option("render", "--shaders").value, ValueKind::Folder);
    EXPECT_EQ(cli.option("bench", "--out").value, ValueKind::Folder);
    EXPECT_EQ(cli.option("compare", "--heatmap").value, ValueKind::File);
    EXPECT_EQ(cli.option("render", "--size").value, ValueKind::Other);
    EXPECT_EQ(cli.option("render", "--explain").value, ValueKind::None);
    EXPECT_EQ(cli.option("", "--version").value, ValueKind::None);
    ASSERT_EQ(cli.command("diff").positionals.size(), 2u);
    EXPECT_EQ(cli.command("diff").positionals[1].value, ValueKind::File);
    EXPECT_EQ(cli.command("render").positionals.front().names.front(), "MODEL");
    EXPECT_EQ(cli.command("help").positionals.front().value, ValueKind::CommandName);
    EXPECT_EQ(cli.command("completion").positionals.front().choices,
              (std::vector<std::string>{"bash", "zsh"}));
    // A "; " inside parentheses does not end the description's first clause.
    const std::string& budget = cli.option("render", "--max-error").description;
    EXPECT_EQ(std::count(budget.begin(), budget.end(), '('),
              std::count(budget.begin(), budget.end(), ')'))
        << budget;
}

TEST(Completion, TheScriptsOfferWhatTheCommandLineAccepts) {
    const Described cli;
    const std::string bash = bashCompletion(cli.specs);
    const std::string zsh = zshCompletion(cli.specs);
    EXPECT_NE(bash.find("complete -F _shadelab shadelab"), std::string::npos);
    EXPECT_NE(bash.find("render:--mode) COMPREPLY=($(compgen -W \"flat gouraud phong all auto\""),
              std::string::npos)
        << bash;
    EXPECT_NE(bash.find("render:-o|render:--output) _shadelab_paths -f"), std::string::npos)
        << bash;
    EXPECT_NE(bash.find("render:--shaders) _shadelab_paths -d"), std::string::npos) << bash;
    EXPECT_EQ(zsh.rfind("#compdef shadelab\n", 0), 0u);
    EXPECT_NE(zsh.find("'(-o --output)'{-o+,--output=}'[output PNG]:value:_files'"),
              std::string::npos)
        << zsh;
    EXPECT_NE(zsh.find("'--mode=[shading mode"), std::string::npos) << zsh;
    EXPECT_NE(zsh.find(":value:(flat gouraud phong all auto)'"), std::string::npos) << zsh;
    EXPECT_NE(zsh.find("'1:SHELL:(bash zsh)'"), std::string::npos) << zsh;
    // A quote in a description ends neither script's word: diff's "idiff's thresholds".
    EXPECT_NE(zsh.find("'diff:compare two images (idiff'\\''s thresholds)'"), std::string::npos)
        << zsh;

    // A new option shows in the scripts with no edit to them (the negative control: a name
    // the command line does not have is in neither).
    EXPECT_EQ(bash.find("--glitter"), std::string::npos);
    EXPECT_EQ(zsh.find("--glitter"), std::string::npos);
    Described changed;
    changed.app.get_subcommand("render")
        ->add_option("--glitter", "a test-only path")
        ->type_name("FILE");
    changed.specs = describeCommandLine(changed.app);
    EXPECT_NE(bashCompletion(changed.specs).find("render:--glitter) _shadelab_paths -f"),
              std::string::npos);
    EXPECT_NE(zshCompletion(changed.specs).find("'--glitter=[a test-only path]:value:_files'"),
              std::string::npos);
}

} // namespace
} // namespace shadelab::cli
