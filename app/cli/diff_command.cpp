// shadelab diff A.png B.png: idiff's comparison of any two images, with coverage and heatmap.
#include <iostream>
#include <memory>
#include <sstream>

#include "cli/commands.h"
#include "cli/compare_options.h"
#include "core/error.h"
#include "core/image_io.h"

namespace shadelab::cli {
namespace {

struct DiffCommand {
    std::string first, second;
    std::optional<std::string> background;
    CompareOptions compare;

    int run() const {
        const CompareThresholds thresholds = toThresholds(compare);
        const Image a = readImage(first);
        const Image b = readImage(second);
        if (a.width() != b.width() || a.height() != b.height())
            throw Error("{} is {}x{} but {} is {}x{}: cannot compare images of different sizes",
                        first, a.width(), a.height(), second, b.width(), b.height());
        std::optional<Rgba8> backgroundColor;
        if (background) {
            unsigned r = 0, g = 0, b8 = 0, alpha = 255;
            const int n = std::sscanf(background->c_str(), "%u,%u,%u,%u", &r, &g, &b8, &alpha);
            if ((n != 3 && n != 4) || r > 255 || g > 255 || b8 > 255 || alpha > 255)
                throw Error("--background '{}': expected R,G,B[,A] in 0..255", *background);
            backgroundColor =
                Rgba8{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                      static_cast<std::uint8_t>(b8), static_cast<std::uint8_t>(alpha)};
        }
        FileSet outputs;
        std::ostringstream report;
        const int exitCode = reportComparison(compareImages(a, b, thresholds, backgroundColor),
                                              compare, a, b, backgroundColor, outputs, report);
        outputs.commit();
        std::cout << report.str();
        return exitCode;
    }
};

} // namespace

Command addDiffCommand(CLI::App& app) {
    auto command = std::make_shared<DiffCommand>();
    CLI::App* sub = app.add_subcommand("diff", "compare two images (idiff's thresholds); exit 0 "
                                               "within tolerance, 1 over it, 2 on error");
    sub->add_option("A", command->first, "first image")->type_name("FILE")->required();
    sub->add_option("B", command->second, "second image")->type_name("FILE")->required();
    sub->add_option("--background", command->background,
                    "colour of 'nothing drawn', R,G,B[,A] in 0..255, to count coverage");
    addCompareOptions(*sub, command->compare, CompareThresholds{});
    return [command, sub]() { return sub->parsed() ? command->run() : -1; };
}

} // namespace shadelab::cli
