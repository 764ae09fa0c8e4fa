#pragma once
// A suite run as JUnit XML (docs/suite.md, "JUnit"), the test report GitLab, Jenkins and most
// CI systems show: one <testcase> per case, its name split at the first '/' into classname (the
// model, which CI groups by) and name (mode/backend/size/camera). How each status is written:
//   pass, warn                          a passed testcase (a warning's detail in <system-out>)
//   fail, unexpected-pass               <failure type="STATUS" message="...">detail</failure>
//   crash, timeout                      <error type="STATUS" ...> (the case did not finish)
//   flake                               passed, with Maven Surefire's <flakyFailure> (Jenkins
//                                       shows it) and "flake" in <system-out>
//   skip, expected-fail                 <skipped message="...">
// A failing case's heat map is named in <system-out> as [[ATTACHMENT|heatmaps/CASE.png]], which
// GitLab shows beside the test. The run's provenance are the testsuite's <properties>.
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "core/process_info.h"
#include "suite/results.h"

namespace shadelab::suite {

struct JunitOptions {
    std::string suiteName = "shadelab";
    // Failing testcases written (deqp-runner's --limit): the ones after it are left out, and
    // the testsuite's property "failures_not_listed" says how many.
    std::size_t limit = std::numeric_limits<std::size_t>::max();
    // deqp-runner's --template: "{{testcase}}" becomes the case's name (percent-encoded), and the
    // URL is added to a failure's text (a link to the job's artifacts, say).
    std::string urlTemplate;
};

// `text` as XML character data or an attribute value: & < > " ' escaped, and what XML 1.0
// cannot hold (control bytes but tab and line breaks, bytes that are not UTF-8) as \xNN.
std::string xmlEscaped(std::string_view text);

// `text` as a URL's path: every byte but letters, digits, -._~ and '/' as %XX.
std::string percentEncoded(std::string_view text);

// The document for `rows`, with `provenance` (the first row's run) as its properties.
std::string junitXml(const std::vector<ResultRow>& rows, const Provenance& provenance,
                     const JunitOptions& options = {});

} // namespace shadelab::suite
