#include "bench/progress.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

namespace shadelab::bench {
namespace {

std::string cut(const std::string& text, std::size_t width) {
    if (text.size() <= width) return text;
    if (width <= 3) return text.substr(0, width);
    return fmt::format("{}...", text.substr(0, width - 3));
}

} // namespace

std::string formatDuration(double seconds) {
    if (!std::isfinite(seconds) || seconds < 0.0 || seconds > 1e9) return "?:??";
    const auto total = static_cast<long long>(std::llround(seconds));
    const long long hours = total / 3600, minutes = total / 60 % 60, rest = total % 60;
    if (hours > 0) return fmt::format("{}:{:02}:{:02}", hours, minutes, rest);
    return fmt::format("{}:{:02}", minutes, rest);
}

std::string formatProgress(int done, int total, double elapsedSeconds, const std::string& label,
                           int width) {
    if (width <= 0) return {};
    total = std::max(total, 0);
    done = std::clamp(done, 0, total);
    const double elapsed = std::isfinite(elapsedSeconds) ? std::max(elapsedSeconds, 0.0) : 0.0;
    const std::string counts = fmt::format("{}/{}", done, total);
    const std::string remaining =
        fmt::format("~{}", done > 0 ? formatDuration(elapsed / done * (total - done)) : "?:??");
    const std::string times =
        fmt::format("{} elapsed  {} left", formatDuration(elapsed), remaining);
    // Never a line break in the label: it would break the redraw.
    std::string what = label;
    std::replace_if(
        what.begin(), what.end(), [](char c) { return c == '\n' || c == '\r' || c == '\t'; }, ' ');

    const auto bar = [&](int cells) {
        const int filled =
            total > 0 ? static_cast<int>(static_cast<long long>(done) * cells / total) : 0;
        return fmt::format("[{}{}]", std::string(static_cast<std::size_t>(filled), '#'),
                           std::string(static_cast<std::size_t>(cells - filled), '.'));
    };
    const auto line = [&](int cells, const std::string& middle, const std::string& tail) {
        std::string text = fmt::format("{} {}", bar(cells), counts);
        for (const std::string* part : {&middle, &tail})
            if (!part->empty()) text += fmt::format("  {}", *part);
        return text;
    };
    const auto w = static_cast<std::size_t>(width);
    constexpr int kWideBar = 30, kNarrowBar = 10;

    // The bar shrinks first, to what is left beside everything else.
    if (const std::size_t besideBar = line(0, times, what).size(); besideBar + kNarrowBar <= w)
        return line(static_cast<int>(std::min<std::size_t>(kWideBar, w - besideBar)), times, what);
    // Then the label is cut (down to 4 characters), then left out.
    const std::size_t withoutLabel = line(kNarrowBar, times, "").size();
    if (withoutLabel + 2 + 4 <= w) return line(kNarrowBar, times, cut(what, w - withoutLabel - 2));
    if (withoutLabel <= w) return line(kNarrowBar, times, "");
    // Then the elapsed time goes, then the remaining; last, everything is cut.
    if (const std::string left = line(kNarrowBar, remaining + " left", ""); left.size() <= w)
        return left;
    return cut(line(kNarrowBar, "", ""), w);
}

int terminalColumns(int fd) {
    winsize size{};
    if (::ioctl(fd, TIOCGWINSZ, &size) == 0 && size.ws_col > 0) return size.ws_col;
    return 80;
}

ProgressBar::ProgressBar(bool enabled, std::FILE* stream)
    : stream_(stream), active_(enabled && stream && ::isatty(::fileno(stream)) == 1),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(int done, int total, const std::string& label) {
    if (!active_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done == lastDone_ && now - lastDraw_ < std::chrono::milliseconds(50)) return;
    lastDone_ = done;
    lastDraw_ = now;
    // One column short of the width: writing the last column makes some terminals wrap.
    const int width = terminalColumns(::fileno(stream_)) - 1;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    std::string text = formatProgress(done, total, elapsed, label, width);
    const std::size_t length = text.size();
    if (length < drawnLength_) text.append(drawnLength_ - length, ' '); // blank a longer old line
    std::fprintf(stream_, "\r%s", text.c_str());
    std::fflush(stream_);
    drawnLength_ = length;
}

void ProgressBar::finish() {
    if (!active_ || drawnLength_ == 0) return;
    std::fprintf(stream_, "\r%s\r", std::string(drawnLength_, ' ').c_str());
    std::fflush(stream_);
    drawnLength_ = 0;
    lastDone_ = -1;
}

} // namespace shadelab::bench
