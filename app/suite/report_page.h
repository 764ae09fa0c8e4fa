#pragma once
// report.html's style and script: app/suite/report_page.css and report_page.js, built into the
// binary by cmake/EmbedText.cmake.
#include <string_view>

namespace shadelab::suite {

std::string_view reportPageCss();
std::string_view reportPageJs();

} // namespace shadelab::suite
