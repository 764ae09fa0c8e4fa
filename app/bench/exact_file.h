#pragma once
// An exact image on disk, for the shards of one bench that share them (`bench --exact-dir`):
// the colour, and the per-pixel coverage and specular weighting the bench's errors read, which
// a PNG cannot hold. The file names what it was computed for (scene, size, lights, samples,
// shininess, the build); a file for anything else is refused, not used.
//
// SCENE-WxH[-Nlights].exact: the line "shadelab exact image 1", a line of JSON (the key), then
// W*H RGBA8 pixels (rows top to bottom), W*H coverage and W*H specular floats (IEEE binary32,
// little-endian).
#include <filesystem>
#include <optional>
#include <string>

#include "bench/bench_run.h"

namespace shadelab::bench {

// What an exact image depends on, besides the code that computes it.
struct ExactKey {
    std::string scene;
    Size size;
    int lights = 1;
    int samples = 4;
    float shininess = 32.0f;
    std::string build; // "0.9.0 abc1234": another build may compute another image
};

ExactKey exactKeyOf(const ExactImage& image, const BenchConfig& config);
std::string
exactFileName(const ExactKey& key); // "sphere-800x600.exact", "lights-800x600-4lights.exact"

std::string encodeExactFile(const ExactKey& key, const exact::ExactResult& result);

// The image in `dir` for `key`: none when the file does not exist. Throws Error naming the
// file and the problem when it is not an exact image file, is cut short or holds values no
// exact image has, or was computed for another key (naming the first field that differs).
std::optional<exact::ExactResult> readExactFile(const std::filesystem::path& dir,
                                                const ExactKey& key);

} // namespace shadelab::bench
