#include "core/process_info.h"

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iterator>
#include <thread>

#include <fmt/format.h>

#include "core/build_info.h"
#include "core/error.h"
#include "core/json_read.h"

namespace shadelab {
namespace {

std::string shellWord(const std::string& word) {
    const bool plain = !word.empty() &&
                       word.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz"
                                              "0123456789_./:=,+-") == std::string::npos;
    if (plain) return word;
    const bool control = std::any_of(word.begin(), word.end(), [](char c) {
        return static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (!control) {
        std::string quoted = "'";
        for (const char c : word)
            quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return quoted + "'";
    }
    // $'...': every byte the line must not hold literally is an escape.
    std::string quoted = "$'";
    for (const char c : word) {
        const auto byte = static_cast<unsigned char>(c);
        if (c == '\\' || c == '\'')
            quoted += std::string("\\") + c;
        else if (c == '\n')
            quoted += "\\n";
        else if (c == '\t')
            quoted += "\\t";
        else if (byte < 0x20 || byte == 0x7f)
            quoted += fmt::format("\\x{:02x}", byte);
        else
            quoted += c;
    }
    return quoted + "'";
}

} // namespace

std::string shellCommandLine(const std::vector<std::string>& words) {
    std::string line;
    for (const std::string& word : words) {
        if (!line.empty()) line += ' ';
        line += shellWord(word);
    }
    return line;
}

std::string thisCommandLine() {
    std::ifstream in("/proc/self/cmdline", std::ios::binary);
    const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::vector<std::string> words;
    for (std::size_t start = 0; start < raw.size();) { // NUL-terminated words
        const std::size_t end = std::min(raw.find('\0', start), raw.size());
        words.push_back(raw.substr(start, end - start));
        start = end + 1;
    }
    return shellCommandLine(words);
}

std::string utcTimestamp(std::chrono::system_clock::time_point time) {
    const std::time_t seconds = std::chrono::system_clock::to_time_t(time);
    std::tm utc{};
    gmtime_r(&seconds, &utc);
    return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}Z", utc.tm_year + 1900, utc.tm_mon + 1,
                       utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec);
}

std::string machineDescription() {
    std::ifstream in("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    return fmt::format("{} ({} hardware threads)", model, std::thread::hardware_concurrency());
}

Provenance startProvenance() {
    return {.version = shadelabVersion(),
            .commit = shadelabCommit(),
            .date = utcTimestamp(std::chrono::system_clock::now()),
            .commandLine = thisCommandLine(),
            .machine = machineDescription(),
            .drivers = {}};
}

nlohmann::json provenanceJson(const Provenance& p) {
    return {{"shadelab_version", p.version}, {"commit", p.commit},   {"date", p.date},
            {"command_line", p.commandLine}, {"machine", p.machine}, {"drivers", p.drivers}};
}

Provenance provenanceFromJson(const nlohmann::json& object, const std::string& where) {
    Provenance p{.version = jsonString(object, "shadelab_version", where, 256),
                 .commit = jsonString(object, "commit", where, 256),
                 .date = jsonString(object, "date", where, 256),
                 .commandLine = jsonString(object, "command_line", where),
                 .machine = jsonString(object, "machine", where, 4096),
                 .drivers = {}};
    const nlohmann::json& drivers = jsonObject(object, "drivers", where);
    if (drivers.size() > 64)
        throw Error("{}: \"drivers\" names {} backends, more than 64", where, drivers.size());
    for (const auto& [backend, driver] : drivers.items())
        p.drivers.emplace(
            backend, jsonStringValue(driver, fmt::format("{}.drivers.{}", where, backend), 4096));
    return p;
}

} // namespace shadelab
