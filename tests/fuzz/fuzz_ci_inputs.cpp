// libFuzzer target over the files a CI job from a stranger hands shadelab: suite files, the
// expectation files, CSV, results.csv, and a run folder's run.json and report.json. The first
// byte picks the reader (modulo their count), the rest is the file; any input must be read or
// refused with shadelab::Error. A crash, a hang, a sanitizer report, a leak or an escaping
// exception is a bug. Built with clang (tests/fuzz/run_fuzz.sh, which writes the seeds: keep
// its selector bytes in step with Reader below).
//
// Not here: bench.json (bench::resultsFromText). bench_table.cpp needs bench_run.cpp
// (exactImageStem, BenchRow's figures), which draws through render::SceneRenderer: GL and
// every renderer.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/csv.h"
#include "core/error.h"
#include "suite/expectations.h"
#include "suite/results.h"
#include "suite/run_record.h"
#include "suite/suite_file.h"

namespace {

namespace fs = std::filesystem;
using namespace shadelab;

enum class Reader : std::uint8_t {
    SuiteToml,
    SuiteJson,
    Baseline,
    Skips,
    Flakes,
    Csv,
    Results,
    RunFolder,
    Count
};

// The folder the files are written to, emptied before every input so that nothing an earlier
// input wrote is there to be globbed or read. Its name is fixed (run_fuzz.sh names one per build
// folder): it is in the messages, and a name that changed from run to run (a process id) would
// change what comparison tracing feeds the mutations, and with it a --runs verdict.
const fs::path& freshFolder() {
    static const fs::path folder = [] {
        const char* given = std::getenv("SHADELAB_FUZZ_CI_DIR");
        return given && *given ? fs::path(given) : fs::temp_directory_path() / "shadelab-fuzz-ci";
    }();
    std::error_code error;
    fs::remove_all(folder, error);
    if (!fs::create_directories(folder, error) && !fs::is_directory(folder)) {
        std::fprintf(stderr, "fuzz: cannot make %s: %s\n", folder.c_str(), error.message().c_str());
        std::abort(); // the harness's own failure, not a finding in shadelab
    }
    return folder;
}

fs::path writeFile(const fs::path& path, std::string_view bytes) {
    std::ofstream out(path, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) {
        std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
        std::abort();
    }
    return path;
}

// Case names the expectations are asked about: a plain one, one the seeds' patterns match, and
// one of 30,000 bytes (a pattern's cost must stay linear in the name, whatever the pattern).
const std::vector<std::string>& caseNames() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> list{"a/b", "teapot/phong/egl/96x72/default", "xyxyz", ""};
        std::string longName;
        while (longName.size() < 30'000)
            longName += "model-x/phong/egl/96x72/";
        longName.resize(30'000);
        list.push_back(longName);
        return list;
    }();
    return names;
}

void readExpectations(std::string_view bytes, Reader reader) {
    const fs::path file = writeFile(freshFolder() / "expectations", bytes);
    const auto as = [&](Reader r) {
        return reader == r ? std::optional<fs::path>(file) : std::nullopt;
    };
    const suite::Expectations e =
        suite::loadExpectations(as(Reader::Baseline), as(Reader::Skips), as(Reader::Flakes));
    for (const std::string& name : caseNames()) {
        (void)e.skipped(name);
        (void)e.statusOf(name, "fail");
    }
}

void readInput(Reader reader, std::string_view bytes) {
    switch (reader) {
    case Reader::SuiteToml:
    case Reader::SuiteJson: {
        // A glob from the root or climbing out of the folder ("/*/*/*/*", "../../*/*/*") walks the
        // machine's disk: 1.6 s and 380 MiB for four levels here, over ten minutes for six, a
        // cost that is the disk's, not shadelab's. So no input that could spell one: "**" (glob(3)
        // reads it as "*"), a wildcard after a slash, or an escaped slash ("\u002F", TOML and
        // JSON).
        for (const std::string_view walk : {"/*", "**", "/?", "/[", "002f", "002F"})
            if (bytes.find(walk) != std::string_view::npos) return;
        const char* name = reader == Reader::SuiteToml ? "x.toml" : "x.json";
        (void)suite::loadSuite(writeFile(freshFolder() / name, bytes));
        return;
    }
    case Reader::Baseline:
    case Reader::Skips:
    case Reader::Flakes:
        readExpectations(bytes, reader);
        return;
    case Reader::Csv: {
        CsvReader csv(bytes, 22, "fuzz"); // results.csv's field count
        while (csv.next())
            (void)csv.where();
        return;
    }
    case Reader::Results:
        (void)suite::parseResults(bytes, "fuzz");
        return;
    case Reader::RunFolder: {
        // The same bytes as both files: one seed is a run.json, another a report.json.
        const fs::path& folder = freshFolder();
        writeFile(folder / "run.json", bytes);
        writeFile(folder / "report.json", bytes);
        try {
            (void)suite::readRunRecord(folder);
        } catch (const Error&) {
        }
        (void)suite::readReportRecord(folder);
        return;
    }
    case Reader::Count:
        break;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const auto reader = static_cast<Reader>(data[0] % static_cast<std::uint8_t>(Reader::Count));
    const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        readInput(reader, bytes);
    } catch (const Error&) {
    }
    return 0;
}
