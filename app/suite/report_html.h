#pragma once
// report.html (docs/suite.md, "The report in a browser"): one page a person opens from the run's
// folder, with no server and no network. The counts, the run's provenance, a table of every case
// that filters by status, model and name, and per failing case the result, the expected image
// and the heat map side by side, with a magnifier at the same pixel of all three, and the
// commands that reproduce it. The images are the run's files beside it (actual/, expected/,
// heatmaps/), linked, not inlined: a page of a 1,000-case run stays small and opens at once.
//
// Every value in the page is a stranger's (a results.csv read back, a shard's rows): each is
// escaped as markup, and the page's Content-Security-Policy runs only its own script (a nonce),
// loads nothing but images, and sends nothing anywhere.
#include <functional>
#include <string>
#include <vector>

#include "core/process_info.h"
#include "suite/results.h"

namespace shadelab::suite {

struct HtmlReportOptions {
    std::string suiteName = "shadelab";
    // The suite file the run ran: the reproducing `suite run` command names it ("": left out).
    std::string suiteFile;
    // The run folder's path from the report's folder, ending in '/' ("" when they are one).
    std::string linkPrefix;
    // Whether the run folder holds FILE (relative to it, as heatmapFile gives): a file that is
    // not there is said to be missing rather than linked.
    std::function<bool(const std::string& file)> kept;
    // A case's `shadelab compare` command line, where known ("": none). suite run knows its
    // cases; a merge of shards run elsewhere does not.
    std::function<std::string(const std::string& caseName)> compareCommand;
    // The Content-Security-Policy nonce of the page's style and script: random when empty.
    std::string nonce;
};

// `text` as HTML text or a quoted attribute's value (XML's escaping, which HTML5 reads alike).
std::string htmlEscaped(std::string_view text);

std::string htmlReport(const std::vector<ResultRow>& rows, const Provenance& provenance,
                       const HtmlReportOptions& options);

} // namespace shadelab::suite
