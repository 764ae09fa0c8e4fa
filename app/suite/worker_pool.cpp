#include "suite/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

#include <fmt/format.h>

#include "core/error.h"
#include "core/files.h"
#include "core/text.h"

extern char** environ;

namespace shadelab::suite {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kLogTail = 64u << 10; // of a worker's stderr per case

void closeFd(int& fd) {
    if (fd >= 0) ::close(fd);
    fd = -1;
}

std::string signalName(int signal) {
    const char* abbreviation = ::sigabbrev_np(signal);
    return abbreviation ? fmt::format("signal {} (SIG{})", signal, abbreviation)
                        : fmt::format("signal {}", signal);
}

// Appends what `fd` (non-blocking; -1: none) holds now to `into`.
void drain(int fd, std::string& into) {
    char buffer[65536];
    ssize_t n;
    while (fd >= 0 && (n = ::read(fd, buffer, sizeof buffer)) > 0)
        into.append(buffer, static_cast<std::size_t>(n));
}

// The last non-empty line of a log, printable, for the result's one-line detail.
std::string lastLine(const std::string& log) {
    std::size_t end = log.find_last_not_of("\r\n");
    if (end == std::string::npos) return "";
    const std::size_t begin = log.rfind('\n', end);
    std::string line = log.substr(begin == std::string::npos ? 0 : begin + 1,
                                  end - (begin == std::string::npos ? 0 : begin + 1) + 1);
    if (line.size() > 300) line = line.substr(0, 300) + "...";
    return printable(line);
}

} // namespace

struct WorkerPool::Worker {
    pid_t pid = -1;
    int toWorker = -1, fromWorker = -1, errors = -1;
    std::string pending;                // stdout read but not yet a whole line
    std::string log;                    // stderr during the current case
    std::optional<std::size_t> request; // the case it is on
    Clock::time_point started, deadline;
    bool outputClosed = false;
    bool ready = false; // its "ready" line came
};

WorkerPool::WorkerPool(std::vector<std::string> command, int jobs, double timeoutSeconds,
                       bool workerPerCase)
    : command_(std::move(command)), jobs_(std::max(1, jobs)), timeoutSeconds_(timeoutSeconds),
      workerPerCase_(workerPerCase), workers_(jobs_) {}

WorkerPool::~WorkerPool() {
    for (Worker& worker : workers_)
        stop(worker);
}

namespace {

// A worker's stdin, stdout and stderr pipes ([0] the read end); none left open when one of
// them cannot be made.
using Pipes = std::array<std::array<int, 2>, 3>;
Pipes makePipes() {
    Pipes pipes{};
    for (std::size_t i = 0; i < pipes.size(); ++i)
        if (::pipe2(pipes[i].data(), O_CLOEXEC) != 0) {
            const int error = errno;
            for (std::size_t j = 0; j < i; ++j)
                ::close(pipes[j][0]), ::close(pipes[j][1]);
            throw Error("suite run: cannot make a pipe: {}", std::strerror(error));
        }
    return pipes;
}

// Starts `command` on the pipes' worker ends, in a process group of its own, with every signal
// at its default and none blocked (the runner's handlers are not the worker's). Returns
// posix_spawn's status.
int spawnWorker(std::vector<std::string>& command, const Pipes& pipes, pid_t& pid) {
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, pipes[0][0], 0);
    posix_spawn_file_actions_adddup2(&actions, pipes[1][1], 1);
    posix_spawn_file_actions_adddup2(&actions, pipes[2][1], 2);
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGDEF |
                                              POSIX_SPAWN_SETSIGMASK);
    posix_spawnattr_setpgroup(&attributes, 0);
    sigset_t all, none;
    sigfillset(&all);
    sigdelset(&all, SIGKILL);
    sigdelset(&all, SIGSTOP);
    sigemptyset(&none);
    posix_spawnattr_setsigdefault(&attributes, &all); // the runner's handlers are not the worker's
    posix_spawnattr_setsigmask(&attributes, &none);
    std::vector<char*> argv;
    for (std::string& word : command)
        argv.push_back(word.data());
    argv.push_back(nullptr);
    const int status =
        ::posix_spawn(&pid, command[0].c_str(), &actions, &attributes, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    return status;
}

} // namespace

void WorkerPool::start(Worker& w) {
    const Pipes pipes = makePipes();
    const int status = spawnWorker(command_, pipes, w.pid);
    ::close(pipes[0][0]), ::close(pipes[1][1]), ::close(pipes[2][1]);
    if (status != 0) {
        ::close(pipes[0][1]), ::close(pipes[1][0]), ::close(pipes[2][0]);
        w.pid = -1;
        throw Error("suite run: cannot start a worker ({}): {}", command_[0],
                    std::strerror(status));
    }
    w.toWorker = pipes[0][1];
    w.fromWorker = pipes[1][0];
    w.errors = pipes[2][0];
    ::fcntl(w.fromWorker, F_SETFL, O_NONBLOCK);
    ::fcntl(w.errors, F_SETFL, O_NONBLOCK);
    w.pending.clear();
    w.log.clear();
    w.outputClosed = false;
    w.ready = false;
    ++started_;
}

void WorkerPool::stop(Worker& w) {
    closeFd(w.toWorker);
    closeFd(w.fromWorker);
    closeFd(w.errors);
    if (w.pid > 0) {
        ::kill(w.pid, SIGKILL);
        while (::waitpid(w.pid, nullptr, 0) < 0 && errno == EINTR) {
        }
    }
    w.pid = -1;
    w.request.reset();
}

std::vector<std::string> WorkerPool::finish(double graceSeconds) {
    for (Worker& w : workers_)
        closeFd(w.toWorker);
    std::vector<std::string> problems;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(graceSeconds));
    for (Worker& w : workers_) {
        if (w.pid < 0) continue;
        std::string said;
        int status = 0;
        pid_t reaped = 0;
        while ((reaped = ::waitpid(w.pid, &status, WNOHANG)) == 0 && Clock::now() < deadline) {
            drain(w.errors, said);
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        if (reaped == w.pid) drain(w.errors, said);
        if (reaped != w.pid) {
            problems.push_back(
                fmt::format("worker {} did not end within {} s of its input closing; killed", w.pid,
                            graceSeconds));
        } else {
            w.pid = -1;
            if (WIFSIGNALED(status))
                problems.push_back(fmt::format("worker ended by {}", signalName(WTERMSIG(status))));
            else if (WEXITSTATUS(status) != 0)
                problems.push_back(
                    fmt::format("worker exited with status {}", WEXITSTATUS(status)));
            else
                said.clear();
        }
        if (!problems.empty() && !said.empty()) problems.back() += ":\n" + said;
        stop(w);
    }
    return problems;
}

struct WorkerPool::Batch {
    const std::vector<CaseRequest>& requests;
    const std::function<void(std::size_t, WorkerResult)>& done;
    Clock::duration timeout;
    std::size_t next = 0, finished = 0;
};

void WorkerPool::run(const std::vector<CaseRequest>& requests,
                     const std::function<void(std::size_t, WorkerResult)>& done, int stopFd) {
    Batch batch{.requests = requests,
                .done = done,
                .timeout = std::chrono::duration_cast<Clock::duration>(
                    std::chrono::duration<double>(timeoutSeconds_))};
    while (batch.finished < requests.size()) {
        giveIdleWorkersCases(batch);
        if (!pollAndRead(batch, stopFd)) {
            for (Worker& w : workers_)
                stop(w);
            return;
        }
        reapDeadWorkers(batch);
        killLateWorkers(batch);
    }
}

// Ends `w`'s case as crash or timeout, and the worker with it.
void WorkerPool::lose(Batch& batch, Worker& w, const std::string& status, const std::string& why) {
    WorkerResult result;
    const std::size_t index = *w.request;
    result.outcome.name = batch.requests[index].suiteCase.name;
    result.outcome.status = status;
    result.outcome.seconds = std::chrono::duration<double>(Clock::now() - w.started).count();
    result.log = w.log;
    const std::string last = lastLine(w.log);
    result.outcome.detail = last.empty() ? why : why + ": " + last;
    stop(w);
    ++batch.finished;
    batch.done(index, std::move(result));
}

// Gives every idle worker the next case.
void WorkerPool::giveIdleWorkersCases(Batch& batch) {
    for (Worker& w : workers_) {
        if (w.request || batch.next >= batch.requests.size()) continue;
        if (w.pid < 0) start(w);
        const std::string line = protocolLine(toJson(batch.requests[batch.next]));
        w.request = batch.next++;
        w.log.clear();
        w.started = Clock::now();
        w.deadline = w.started + batch.timeout;
        if (writeAll(w.toWorker, line.data(), line.size()) != 0)
            w.outputClosed = true; // it died: reaped below as a crash
    }
}

// Until the nearest deadline; no wait while a worker's output has ended (it is reaped now).
int WorkerPool::pollWaitMs() const {
    auto nearest = Clock::time_point::max();
    for (const Worker& w : workers_)
        if (w.request) nearest = std::min(nearest, w.deadline);
    const bool anyClosed = std::any_of(workers_.begin(), workers_.end(),
                                       [](const Worker& w) { return w.request && w.outputClosed; });
    if (anyClosed || nearest == Clock::time_point::max()) return 0;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(nearest - Clock::now()).count();
    return static_cast<int>(std::clamp<long long>(left + 1, 0, 60'000));
}

bool WorkerPool::pollAndRead(Batch& batch, int stopFd) {
    std::vector<pollfd> fds;
    std::vector<std::pair<Worker*, bool>> owners; // the worker, and whether it is its stdout
    if (stopFd >= 0) fds.push_back({stopFd, POLLIN, 0}), owners.emplace_back(nullptr, false);
    for (Worker& w : workers_) {
        if (!w.request) continue;
        if (w.fromWorker >= 0 && !w.outputClosed)
            fds.push_back({w.fromWorker, POLLIN, 0}), owners.emplace_back(&w, true);
        if (w.errors >= 0) fds.push_back({w.errors, POLLIN, 0}), owners.emplace_back(&w, false);
    }
    const int ready = ::poll(fds.data(), fds.size(), pollWaitMs());
    if (ready < 0 && errno != EINTR) throw Error("suite run: poll: {}", std::strerror(errno));
    if (stopFd >= 0 && ready > 0 && (fds[0].revents & POLLIN)) return false;
    for (std::size_t i = 0; ready > 0 && i < fds.size(); ++i) {
        Worker* w = owners[i].first;
        if (!w || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        readPipe(batch, *w, owners[i].second);
    }
    return true;
}

// What one of `w`'s pipes holds now: its stderr kept as the case's log (the tail), its stdout's
// lines taken as its answers.
void WorkerPool::readPipe(Batch& batch, Worker& w, bool isOutput) {
    char buffer[65536];
    const int fd = isOutput ? w.fromWorker : w.errors;
    if (fd < 0) return;
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
    if (!isOutput) {
        if (n <= 0)
            closeFd(w.errors);
        else {
            w.log.append(buffer, static_cast<std::size_t>(n));
            if (w.log.size() > kLogTail) w.log.erase(0, w.log.size() - kLogTail);
        }
        return;
    }
    if (n <= 0) {
        w.outputClosed = true;
        return;
    }
    w.pending.append(buffer, static_cast<std::size_t>(n));
    takeLines(batch, w);
}

void WorkerPool::takeLines(Batch& batch, Worker& w) {
    auto newline = w.pending.find('\n');
    // The worker's first line says it is ready, and how long its start took.
    if (newline != std::string::npos && !w.ready) {
        const std::string line = w.pending.substr(0, newline);
        w.pending.erase(0, newline + 1);
        if (!takeReadyLine(batch, w, line)) return;
        newline = w.pending.find('\n');
    }
    if (newline == std::string::npos || !w.request) return;
    const std::string line = w.pending.substr(0, newline);
    w.pending.erase(0, newline + 1);
    takeOutcome(batch, w, line);
}

bool WorkerPool::takeReadyLine(Batch& batch, Worker& w, const std::string& line) {
    try {
        startSeconds_ += readySeconds(line);
        w.ready = true;
        // The case's clock starts now: its time limit is for the case, not the start.
        w.started = Clock::now();
        w.deadline = w.started + batch.timeout;
        return true;
    } catch (const std::exception& e) {
        lose(batch, w, "crash",
             fmt::format("the worker did not start as a worker ({})", printable(e.what())));
        return false;
    }
}

void WorkerPool::takeOutcome(Batch& batch, Worker& w, const std::string& line) {
    WorkerResult result;
    try {
        result.outcome = outcomeFrom(nlohmann::json::parse(line));
    } catch (const std::exception& e) {
        lose(batch, w, "crash",
             fmt::format("the worker answered with something else ({})", printable(e.what())));
        return;
    }
    const std::size_t index = *w.request;
    if (result.outcome.name != batch.requests[index].suiteCase.name) {
        lose(batch, w, "crash", "the worker answered for another case");
        return;
    }
    result.log = w.log;
    w.request.reset();
    if (workerPerCase_) stop(w); // the next case gets a fresh worker
    ++batch.finished;
    batch.done(index, std::move(result));
}

// A worker whose output ended died: reap it and record its case as crash.
void WorkerPool::reapDeadWorkers(Batch& batch) {
    for (Worker& w : workers_) {
        if (!w.request || !w.outputClosed) continue;
        int status = 0;
        pid_t reaped = 0;
        for (int tries = 0; tries < 200 && (reaped = ::waitpid(w.pid, &status, WNOHANG)) == 0;
             ++tries)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        drain(w.errors, w.log); // what it said on stderr before it went
        std::string why = w.ready ? "the worker died" : "the worker died while it started";
        if (reaped == w.pid) {
            w.pid = -1;
            why = WIFSIGNALED(status)
                      ? "the worker died of " + signalName(WTERMSIG(status))
                      : fmt::format("the worker exited with status {}", WEXITSTATUS(status));
        }
        lose(batch, w, "crash", why);
    }
}

void WorkerPool::killLateWorkers(Batch& batch) {
    const auto now = Clock::now();
    for (Worker& w : workers_)
        if (w.request && now >= w.deadline)
            lose(batch, w, "timeout",
                 fmt::format("no result within {} s; the worker was killed", timeoutSeconds_));
}

std::vector<std::string> workerCommandFor(std::vector<std::string> command,
                                          const std::vector<CaseRequest>& requests) {
    std::vector<std::string> backends;
    for (const CaseRequest& request : requests)
        for (const std::string& name : {request.suiteCase.backend, request.suiteCase.against})
            if (name != kAgainstGolden &&
                std::find(backends.begin(), backends.end(), name) == backends.end())
                backends.push_back(name);
    if (!backends.empty()) {
        std::string list;
        for (const std::string& name : backends)
            list += (list.empty() ? "" : ",") + name;
        command.insert(command.end(), {"--backends", list});
    }
    return command;
}

} // namespace shadelab::suite
