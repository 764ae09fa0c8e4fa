#pragma once
// A progress bar for a long run, on a terminal only:
//   [#########.........] 12/48  0:23 elapsed  ~0:41 left  sphere:64 phong egl highp 800x600
// redrawn in place with '\r', fitted to the terminal's width, and cleared at the end. When the
// stream is not a terminal (a log, a pipe, CI) it writes nothing: the runner prints its own
// summary.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace shadelab::bench {

// One line of at most `width` characters (plain ASCII), no '\r' or newline. The remaining time
// is extrapolated from the elapsed time per finished item; without a finished item it is
// "~?:?? left". When the line is too wide the bar shrinks (to 10), then the label is cut
// ("...") and left out, then the elapsed and the remaining time go, then everything is cut.
std::string formatProgress(int done, int total, double elapsedSeconds, const std::string& label,
                           int width);

// "0:05", "12:34", "1:02:03"; negative or not finite: "?:??".
std::string formatDuration(double seconds);

class ProgressBar {
public:
    // Draws on `stream` only if `enabled` and the stream is a terminal.
    explicit ProgressBar(bool enabled = true, std::FILE* stream = stderr);
    ~ProgressBar(); // clears the line
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    // `done` of `total` items finished, `label` says what runs now. Redraws at most 20 times a
    // second, always when `done` changes.
    void update(int done, int total, const std::string& label);
    // Clears the line (so that what follows starts in column 0); later updates draw again.
    void finish();

    bool active() const { return active_; }

private:
    std::FILE* stream_;
    bool active_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point lastDraw_{};
    int lastDone_ = -1;
    std::size_t drawnLength_ = 0; // what is on the line now, to blank it
};

// The terminal's width in columns for a file descriptor; 80 if it cannot be told.
int terminalColumns(int fd);

} // namespace shadelab::bench
