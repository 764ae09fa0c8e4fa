#include "viewer/error_view.h"

#include <algorithm>
#include <chrono>

#include "compare/image_compare.h"
#include "core/error.h"
#include "exact/exact_renderer.h"

namespace shadelab::viewer {

const char* toString(ErrorReference reference) {
    return reference == ErrorReference::Phong ? "Phong" : "exact";
}

namespace {

int largestDifference(const Image& a, const Image& b) {
    int largest = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x)
            largest = std::max(largest, channelDifference(a.at(x, y), b.at(x, y)));
    return largest;
}

} // namespace

ErrorResult makeErrorMaps(const ErrorJob& job) {
    const auto start = std::chrono::steady_clock::now();
    ErrorResult result;
    result.number = job.number;
    try {
        // One thread for the exact image: the other core keeps drawing the window.
        const Image reference = job.reference == ErrorReference::Phong
                                    ? *job.phong
                                    : exact::renderExact(*job.scene, job.frame, {4, 1});
        for (const Image& pane : job.panes) {
            result.heatmaps.push_back(differenceHeatmap(pane, reference, job.background));
            result.maxError.push_back(largestDifference(pane, reference));
        }
    } catch (const Error& e) {
        result.heatmaps.clear();
        result.maxError.clear();
        result.error = e.what();
    }
    result.madeInMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return result;
}

ErrorWorker::ErrorWorker() : thread_([this] { work(); }) {}

ErrorWorker::~ErrorWorker() {
    {
        const std::lock_guard lock(mutex_);
        stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
}

void ErrorWorker::submit(ErrorJob job) {
    {
        const std::lock_guard lock(mutex_);
        next_ = std::move(job);
    }
    changed_.notify_all();
}

bool ErrorWorker::busy() const {
    const std::lock_guard lock(mutex_);
    return working_ || next_.has_value();
}

std::optional<ErrorResult> ErrorWorker::take() {
    const std::lock_guard lock(mutex_);
    std::optional<ErrorResult> result = std::move(done_);
    done_.reset();
    return result;
}

void ErrorWorker::work() {
    std::unique_lock lock(mutex_);
    while (true) {
        changed_.wait(lock, [this] { return stop_ || next_.has_value(); });
        if (stop_) return;
        const ErrorJob job = std::move(*next_);
        next_.reset();
        working_ = true;
        lock.unlock();
        ErrorResult result = makeErrorMaps(job);
        lock.lock();
        working_ = false;
        if (stop_) return;
        done_ = std::move(result);
    }
}

} // namespace shadelab::viewer
