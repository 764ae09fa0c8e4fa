// The command line's conventions (app/cli/usage.h): suggestions for typos, the one-line parse
// errors that point at the command's help, the last of a repeated option winning, help that
// lists only what a command uses, and options that no backend of the command would read.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli/command_line.h"
#include "cli/render_options.h"
#include "cli/usage.h"
#include "core/error.h"
#include "core/suggest.h"

namespace shadelab::cli {
namespace {

// shadelab's command line as main() builds it (no command is run).
struct CommandLine {
    CLI::App app{"shadelab"};
    std::vector<Command> commands;

    CommandLine() : commands(addCommandLine(app)) {}

    // "" if the arguments parse, else the line shadelab prints after "shadelab: ".
    std::string errorOf(std::vector<std::string> args) {
        args.insert(args.begin(), "/usr/local/bin/shadelab-renamed");
        std::vector<const char*> argv;
        for (const std::string& arg : args)
            argv.push_back(arg.c_str());
        try {
            app.parse(static_cast<int>(argv.size()), argv.data());
        } catch (const CLI::ParseError& e) {
            return describeParseError(app, e);
        }
        return "";
    }
};

TEST(Suggest, CountsTyposAsEdits) {
    EXPECT_EQ(editDistance("render", "render"), 0u);
    EXPECT_EQ(editDistance("rendr", "render"), 1u);  // a letter missing
    EXPECT_EQ(editDistance("redner", "render"), 1u); // two letters swapped
    EXPECT_EQ(editDistance("RENDER", "render"), 0u); // case ignored
    EXPECT_EQ(editDistance("", "diff"), 4u);
    EXPECT_EQ(editDistance("kitten", "sitting"), 3u);
}

TEST(Suggest, SuggestsOnlyWhatIsNearOrAnUnambiguousAbbreviation) {
    const std::vector<std::string> commands = {"render", "compare", "diff", "view",
                                               "bench",  "info",    "help"};
    EXPECT_EQ(nearestName("rendr", commands), "render");
    EXPECT_EQ(nearestName("comapre", commands), "compare");
    EXPECT_EQ(nearestName("xyzzy", commands), std::nullopt);
    EXPECT_EQ(nearestName("vw", commands),
              std::nullopt); // two edits from "view": too many for a short word
    const std::vector<std::string> options = {"--backend", "--background", "--size"};
    EXPECT_EQ(nearestName("--backe", options), "--backend");
    EXPECT_EQ(nearestName("--back", options), std::nullopt); // the start of two options
    EXPECT_EQ(nearestName("--backg", options), "--background");
    EXPECT_EQ(didYouMean("--sise", options), "; did you mean '--size'?");
    EXPECT_EQ(didYouMean("--colour", options), "");
}

TEST(CommandLine, AMistypedCommandGetsASuggestionAndThePointerToHelp) {
    CommandLine cli;
    EXPECT_EQ(cli.errorOf({"rendr"}),
              "'rendr' is not a shadelab command; did you mean 'render'? (see shadelab help)");
    CommandLine none;
    EXPECT_EQ(none.errorOf({}), "name a command: render, compare, diff, view, bench, calibrate, "
                                "suite, info, help or completion (see shadelab help)");
    CommandLine far;
    EXPECT_EQ(far.errorOf({"paint"}), "'paint' is not a shadelab command (see shadelab help)");
}

TEST(CommandLine, ACommandsCommandIsNamedWithItsParentAndItsOwnHelp) {
    EXPECT_EQ(
        CommandLine().errorOf({"suite"}),
        "suite: name a command: run, list, merge, junit, report or determinism (see shadelab help "
        "suite)");
    EXPECT_EQ(CommandLine().errorOf({"suite", "rnu"}),
              "suite: 'rnu' is not a suite command; did you mean 'run'? (see shadelab help suite)");
    EXPECT_EQ(CommandLine().errorOf({"suite", "run", "s.toml"}),
              "suite run: --out is required (see shadelab help suite run)");
    EXPECT_EQ(
        CommandLine().errorOf({"suite", "run", "s.toml", "--out", "d", "--jbos", "2"}),
        "suite run: unknown option '--jbos'; did you mean '--jobs'? (see shadelab help suite run)");
    CommandLine cli;
    EXPECT_NE(helpText(cli.app, "suite run").find("Usage: shadelab suite run [OPTIONS] SUITE"),
              std::string::npos);
    EXPECT_NE(helpText(cli.app, "suite").find("list"), std::string::npos);
    // suite worker is started by suite run: no help lists it.
    EXPECT_EQ(helpText(cli.app, "suite").find("\n  worker"), std::string::npos);
    EXPECT_NE(helpText(cli.app, "suite").find("\n  run"), std::string::npos);
    EXPECT_THROW(helpText(cli.app, "suite worker"), Error);
    try {
        helpText(cli.app, "suite lst");
        ADD_FAILURE();
    } catch (const Error& e) {
        EXPECT_STREQ(
            e.what(),
            "help: 'lst' is not a suite command; did you mean 'list'? (see shadelab help suite)");
    }
}

TEST(CommandLine, AnUnknownOptionNamesItsCommandAndTheNearestOption) {
    CommandLine cli;
    EXPECT_EQ(
        cli.errorOf({"render", "-o", "x.png", "--sizee", "8x8"}),
        "render: unknown option '--sizee'; did you mean '--size'? (see shadelab help render)");
    CommandLine equals;
    EXPECT_EQ(equals.errorOf({"diff", "a.png", "b.png", "--failpercnt=3"}),
              "diff: unknown option '--failpercnt'; did you mean '--failpercent'? (see shadelab "
              "help diff)");
    CommandLine value;
    EXPECT_EQ(value.errorOf({"render", "-o", "x.png", "--mode", "phnog"}),
              "render: --mode: 'phnog' is not one of flat, gouraud, phong, all or auto; did you "
              "mean 'phong'? (see "
              "shadelab help render)");
}

TEST(CommandLine, TheLastOfARepeatedOptionWins) {
    CommandLine cli;
    ASSERT_EQ(
        cli.errorOf({"render", "-o", "a.png", "--size", "8x8", "--mode", "flat", "--size", "16x12",
                     "-o", "b.png", "--mode", "phong", "--specular-guard", "--specular-guard"}),
        "");
    const CLI::App* render = cli.app.get_subcommand("render");
    EXPECT_EQ(render->get_option("--size")->as<std::string>(), "16x12");
    EXPECT_EQ(render->get_option("--output")->as<std::string>(), "b.png");
    EXPECT_EQ(render->get_option("--mode")->as<std::string>(), "phong");
    // One model only: a second one is a mistake, not an override.
    CommandLine models;
    EXPECT_NE(models.errorOf({"render", "a.gltf", "b.gltf", "-o", "x.png"}), "");
}

TEST(CommandLine, HelpListsOnlyWhatTheCommandUses) {
    CommandLine cli;
    const std::string view = helpText(cli.app, "view");
    const std::string render = helpText(cli.app, "render");
    for (const char* option : {"--samples", "--reference-precision", "--depth"}) {
        EXPECT_EQ(view.find(option), std::string::npos) << option << " in view's help:\n" << view;
        EXPECT_NE(render.find(option), std::string::npos)
            << option << " missing from render's help";
    }
    // view's --backend names only the window's EGL drivers: no cpu, exact or osmesa.
    EXPECT_NE(view.find("egl:softpipe"), std::string::npos) << view;
    EXPECT_EQ(view.find("osmesa"), std::string::npos) << view;
    // Usage names the program, whatever argv[0] was.
    EXPECT_NE(render.find("\nUsage: shadelab render [OPTIONS] [MODEL]\n"), std::string::npos)
        << render;
    // compare's defaults as a user types them, and its --backend lists what it accepts.
    const std::string compare = helpText(cli.app, "compare");
    EXPECT_NE(compare.find("1.5/255"), std::string::npos) << compare;
    EXPECT_EQ(compare.find("0.00588"), std::string::npos) << compare;
    EXPECT_NE(
        compare.find(
            "the first renderer: egl, egl:llvmpipe, egl:softpipe, egl:zink, osmesa, cpu or exact"),
        std::string::npos)
        << compare;
    try {
        helpText(cli.app, "comapre");
        ADD_FAILURE() << "help of a command that does not exist";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "help: 'comapre' is not a shadelab command; did you mean 'compare'? "
                               "(see shadelab help)");
    }
}

TEST(CommandLine, AnOptionNoBackendOfTheCommandReadsIsRefused) {
    RenderOptions options;
    options.samples = 8;
    try {
        toBackendOptions(options, {BackendKind::Egl});
        ADD_FAILURE() << "--samples with egl was accepted";
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--samples 8: only the exact backend takes samples, and --backend "
                               "egl does not draw with it");
    }
    EXPECT_EQ(
        toBackendOptions(options, {BackendKind::Egl, BackendKind::Exact}).exact.samplesPerAxis, 8);
    options.samples.reset();
    options.referencePrecision = "half";
    EXPECT_THROW(toBackendOptions(options, {BackendKind::Osmesa, BackendKind::Exact}), Error);
    EXPECT_EQ(toBackendOptions(options, {BackendKind::Egl, BackendKind::Cpu}).reference.precision,
              ref::RefPrecision::Half);
}

} // namespace
} // namespace shadelab::cli
