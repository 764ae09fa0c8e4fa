#include "suite/determinism.h"

#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "core/atomic_write.h"
#include "core/error.h"
#include "core/process_info.h"
#include "suite/patterns.h"
#include "suite/suite_file.h"
#include "suite/worker_pool.h"

namespace shadelab::suite {
namespace {

// The selected cases as requests: drawn and compared as a run draws them, no heat map, no
// golden written.
std::vector<CaseRequest> requestsOf(const Suite& suite, const DeterminismOptions& options) {
    std::optional<PatternList> chosen;
    if (options.cases)
        chosen.emplace(std::vector<PatternLine>{{*options.cases, 1}}, "--cases", "--cases");
    std::vector<CaseRequest> requests;
    for (const SuiteCase& c : suite.cases)
        if (!chosen || chosen->matches(c.name))
            requests.push_back({.suiteCase = c,
                                .folder = options.out.parent_path().string(),
                                .heatmap = "",
                                .goldenFolder = suite.goldens.string(),
                                .golden = c.againstGolden() ? c.name + ".png" : "",
                                .updateGolden = false,
                                .attempt = 0,
                                .hashImages = true});
    if (requests.empty())
        throw Error("--cases '{}': matches none of the suite's {} cases",
                    options.cases.value_or(""), suite.cases.size());
    return requests;
}

struct Seen {
    std::map<std::string, int> hashes; // image hash -> runs that drew it
    std::string driver;
};

// How often a case's runs differ from its most common image: (runs - the most common's) / runs.
double rateOf(const Seen& seen, int runs) {
    int most = 0;
    for (const auto& [hash, count] : seen.hashes)
        most = std::max(most, count);
    return static_cast<double>(runs - most) / runs;
}

std::string flakesText(const std::vector<std::pair<std::string, const Seen*>>& differing, int runs,
                       const Provenance& p) {
    std::string text =
        fmt::format("# shadelab suite determinism: {} cold runs, {} case(s) whose images differ\n"
                    "# {}, shadelab {} (commit {}), on {}\n",
                    runs, differing.size(), p.date, p.version,
                    p.commit.empty() ? "unknown" : p.commit, p.machine);
    for (const auto& [name, seen] : differing)
        text += fmt::format("# rate {:.3f} ({} different images in {} runs), {}\n{}\n",
                            rateOf(*seen, runs), seen->hashes.size(), runs, seen->driver,
                            exactPattern(name));
    return text;
}

} // namespace

std::string exactPattern(const std::string& name) {
    std::string pattern = "^";
    for (char c : name) {
        if (std::string_view("\\^$.|?*+()[]{}").find(c) != std::string_view::npos) pattern += '\\';
        pattern += c;
    }
    return pattern + "$";
}

int runDeterminism(const DeterminismOptions& options, std::ostream& out) {
    if (options.runs < 2 || options.runs > 1000)
        throw Error("--runs {}: must be between 2 and 1000 (one run has nothing to differ from)",
                    options.runs);
    const Suite suite = loadSuite(options.suiteFile);
    const std::vector<CaseRequest> requests = requestsOf(suite, options);
    Provenance provenance = startProvenance();
    std::map<std::string, Seen> seen;
    for (int run = 0; run < options.runs; ++run) {
        // Fresh workers each run: nothing of the last run's processes is left.
        WorkerPool pool(workerCommandFor(options.workerCommand, requests),
                        std::min<int>(options.jobs, static_cast<int>(requests.size())),
                        options.timeoutSeconds);
        pool.run(
            requests,
            [&](std::size_t, WorkerResult result) {
                Seen& s = seen[result.outcome.name];
                ++s.hashes[result.outcome.imageHash.empty() ? result.outcome.status
                                                            : result.outcome.imageHash];
                if (!result.outcome.driver.empty()) s.driver = result.outcome.driver;
            },
            -1);
        pool.finish();
    }
    std::vector<std::pair<std::string, const Seen*>> differing;
    for (const CaseRequest& r : requests)
        if (const Seen& s = seen[r.suiteCase.name]; s.hashes.size() > 1)
            differing.emplace_back(r.suiteCase.name, &s);
    FileSet files;
    files.stage(options.out, flakesText(differing, options.runs, provenance));
    files.commit();
    out << fmt::format("suite {}: {} case(s) run {} times cold; {} drew different images{}\n",
                       suite.name, requests.size(), options.runs, differing.size(),
                       differing.empty() ? ""
                                         : fmt::format(", listed in {}", options.out.string()));
    return differing.empty() ? 0 : 1;
}

} // namespace shadelab::suite
