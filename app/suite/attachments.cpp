#include "suite/attachments.h"

namespace shadelab::suite {

std::string heatmapFile(const std::string& caseName) { return "heatmaps/" + caseName + ".png"; }

std::string actualFile(const std::string& caseName) { return "actual/" + caseName + ".png"; }

std::string expectedFile(const std::string& caseName) { return "expected/" + caseName + ".png"; }

std::string logFile(const std::string& caseName) { return "logs/" + caseName + ".log"; }

std::string logNote(const std::string& log) { return " (log: " + log + ")"; }

std::optional<std::string> notedLog(const std::string& detail) {
    const auto log = detail.rfind("(log: ");
    if (log == std::string::npos || detail.back() != ')') return std::nullopt;
    return detail.substr(log + 6, detail.size() - log - 7);
}

} // namespace shadelab::suite
