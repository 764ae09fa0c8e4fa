#pragma once
// E: each pane's error on screen, as `compare --heatmap` draws it (compare/image_compare.h),
// against Phong's image of the same camera or against the exact image (exact/, the procedural
// scenes only). The panes are read back from the window and the heat maps made on a thread of
// their own, one job at a time: the frame is never held up by them, and a pane shows the newest
// finished heat map, said to be stale while the camera, the light or a setting has moved on.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/image.h"
#include "scene/scene.h"
#include "shading/frame.h"

namespace shadelab::viewer {

enum class ErrorReference { Phong, Exact };
const char* toString(ErrorReference reference); // "Phong", "exact"

struct ErrorJob {
    std::uint64_t number = 0;
    ErrorReference reference = ErrorReference::Phong;
    std::vector<Image> panes;     // each pane's image as the window drew it
    std::optional<Image> phong;   // the reference Phong: its image at the panes' size
    const Scene* scene = nullptr; // the reference exact: what it draws (outlives the job)
    Frame frame;                  // and from where, at the panes' size
    Rgba8 background;             // "nothing drawn", for the heat maps' coverage colour
};

struct ErrorResult {
    std::uint64_t number = 0;
    std::vector<Image> heatmaps; // per pane, of its image against the reference
    std::vector<int> maxError;   // per pane, the largest channel difference, 8-bit steps
    double madeInMs = 0.0;
    std::string error; // why there are none (exact cannot draw the scene)
};

// The job's heat maps, made on the calling thread (S: the screenshot's own).
ErrorResult makeErrorMaps(const ErrorJob& job);

class ErrorWorker {
public:
    ErrorWorker();
    ~ErrorWorker(); // a job under way is finished and dropped
    ErrorWorker(const ErrorWorker&) = delete;
    ErrorWorker& operator=(const ErrorWorker&) = delete;

    void submit(ErrorJob job); // replaces a job not started yet
    bool busy() const;         // a job waiting or under way
    std::optional<ErrorResult> take();

private:
    void work();

    mutable std::mutex mutex_;
    std::condition_variable changed_;
    std::optional<ErrorJob> next_;
    std::optional<ErrorResult> done_;
    bool working_ = false, stop_ = false;
    std::thread thread_; // last: started once the members it uses exist
};

} // namespace shadelab::viewer
