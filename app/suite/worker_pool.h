#pragma once
// Long-lived worker processes (`shadelab suite worker`), each fed one case at a time over a
// pipe, as deqp-runner keeps its deqp processes: start-up is paid once per worker. A worker
// that dies during a case (a signal, an exit) has that case recorded as crash, and one that
// gives no answer within the time limit is killed and its case recorded as timeout; either
// way a fresh worker takes the next case. Workers run in a process group of their own, so a
// terminal's Ctrl-C reaches the runner, which stops them itself.
#include <functional>
#include <string>
#include <vector>

#include "suite/case_runner.h"

namespace shadelab::suite {

struct WorkerResult {
    CaseOutcome outcome; // status pass, warn or fail from the worker; crash or timeout from here
    std::string log;     // what the worker wrote to stderr during the case (its tail)
};

class WorkerPool {
public:
    // `command`: the worker's program and arguments ({"/proc/self/exe", "suite", "worker"}).
    // With `workerPerCase` each worker is ended after its case, so every case runs in a fresh
    // one (--reruns: nothing of an earlier case's process state carries over).
    WorkerPool(std::vector<std::string> command, int jobs, double timeoutSeconds,
               bool workerPerCase = false);
    ~WorkerPool(); // kills and reaps whatever still runs
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    // Runs `requests` in order over the workers, calling `done(index, result)` as each ends (in
    // the order they end). Returns early, with the workers killed, once `stopFd` is readable
    // (the signal handler's pipe; -1: none): the cases in flight are then not reported.
    void run(const std::vector<CaseRequest>& requests,
             const std::function<void(std::size_t, WorkerResult)>& done, int stopFd);

    // Ends the idle workers as a worker should end: its input closed, then its exit awaited
    // (up to `graceSeconds` for all), so that what it does on the way out runs (a sanitizer's
    // leak check). Returns a line per worker that did not exit with status 0, each followed by
    // what it wrote to stderr on the way out; those still running then are killed.
    std::vector<std::string> finish(double graceSeconds = 10.0);

    int size() const { return jobs_; } // workers at once
    double startSeconds() const {
        return startSeconds_;
    } // the workers' start-up, summed (their "ready" lines)
    int workersStarted() const {
        return started_;
    } // in all, a crash's or timeout's replacements included

private:
    struct Worker;
    struct Batch; // one run()'s requests, its callback and how far it got
    void start(Worker& worker);
    void stop(Worker& worker);
    void giveIdleWorkersCases(Batch& batch);
    // Waits for the workers' pipes (until the nearest deadline) and reads what came; false once
    // `stopFd` is readable.
    bool pollAndRead(Batch& batch, int stopFd);
    int pollWaitMs() const;
    void readPipe(Batch& batch, Worker& worker, bool isOutput);
    void takeLines(Batch& batch, Worker& worker);
    bool takeReadyLine(Batch& batch, Worker& worker, const std::string& line);
    void takeOutcome(Batch& batch, Worker& worker, const std::string& line);
    void reapDeadWorkers(Batch& batch);
    void killLateWorkers(Batch& batch);
    void lose(Batch& batch, Worker& worker, const std::string& status, const std::string& why);

    std::vector<std::string> command_;
    int jobs_;
    double timeoutSeconds_;
    bool workerPerCase_;
    std::vector<Worker> workers_;
    int started_ = 0;
    double startSeconds_ = 0.0;
};

// The worker's command line for `requests`: `command` and --backends naming the GPU backends
// their cases draw with, which a worker starts before its first case.
std::vector<std::string> workerCommandFor(std::vector<std::string> command,
                                          const std::vector<CaseRequest>& requests);

} // namespace shadelab::suite
