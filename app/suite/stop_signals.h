#pragma once
// The signals that stop a suite run (SIGTERM, SIGINT, SIGHUP), caught while a StopSignals
// lives: the handler notes the signal and writes a byte to a pipe, which the worker pool's
// poll() sees. SIGPIPE is ignored meanwhile: a dead worker's pipe is an error to handle.
#include <signal.h>

namespace shadelab::suite {

class StopSignals {
public:
    StopSignals();
    ~StopSignals();
    StopSignals(const StopSignals&) = delete;
    StopSignals& operator=(const StopSignals&) = delete;
    int fd() const; // readable once a stop signal came

private:
    static constexpr int kSignals[3] = {SIGTERM, SIGINT, SIGHUP};
    struct sigaction previous_[3]{};
    struct sigaction previousPipe_ {};
};

// The stop signal that came (while a StopSignals lived), or 0.
int stopSignalCaught();

// Ends the process by the stop signal that came, as a shell expects of a stopped child (the
// value returned only where the signal's default action is not to end it).
int endBySignal();

} // namespace shadelab::suite
