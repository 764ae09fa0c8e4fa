#include "suite/stop_signals.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "core/error.h"

namespace shadelab::suite {
namespace {

// The signal handler's pipe: a stop is a byte the worker pool's poll() sees.
int stopPipe[2] = {-1, -1};
volatile sig_atomic_t stopSignal = 0;

void onStopSignal(int signal) {
    stopSignal = signal;
    const char byte = 1;
    [[maybe_unused]] const ssize_t n = ::write(stopPipe[1], &byte, 1);
}

} // namespace

StopSignals::StopSignals() {
    if (::pipe2(stopPipe, O_CLOEXEC | O_NONBLOCK) != 0)
        throw Error("suite run: cannot make a pipe: {}", std::strerror(errno));
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (int i = 0; i < 3; ++i)
        ::sigaction(kSignals[i], &action, &previous_[i]);
    struct sigaction ignore {};
    ignore.sa_handler = SIG_IGN;
    ::sigaction(SIGPIPE, &ignore, &previousPipe_); // a dead worker's pipe is an error to handle
}

StopSignals::~StopSignals() {
    for (int i = 0; i < 3; ++i)
        ::sigaction(kSignals[i], &previous_[i], nullptr);
    ::sigaction(SIGPIPE, &previousPipe_, nullptr);
    ::close(stopPipe[0]), ::close(stopPipe[1]);
    stopPipe[0] = stopPipe[1] = -1;
}

int StopSignals::fd() const { return stopPipe[0]; }

int stopSignalCaught() { return stopSignal; }

int endBySignal() {
    const int signal = stopSignal;
    stopSignal = 0;
    ::signal(signal, SIG_DFL);
    ::raise(signal);
    return 128 + signal;
}

} // namespace shadelab::suite
