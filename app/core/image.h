#pragma once
// An RGBA8 image, rows stored top to bottom (row 0 is the top of the picture, as a PNG and a
// viewer show it). GL reads back bottom-up; the GPU renderer flips once on readback.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace shadelab {

// The largest image shadelab makes or reads, on every backend and for every input: GL's
// framebuffer limit on llvmpipe a side, and 64 Mpixel (256 MiB as RGBA8) in all, so that the
// memory a render needs stays a stated function of its size (docs/hostile.md, "Memory").
constexpr int kMaxImageSide = 16384;
constexpr long long kMaxImagePixels = 1LL << 26;

// Throws Error "WHAT WxH: ..." when an image of that size is past either limit.
void checkImageSize(int width, int height, const std::string& what);

struct Rgba8 {
    std::uint8_t r = 0, g = 0, b = 0, a = 0;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

class Image {
public:
    Image() = default;
    Image(int width, int height, Rgba8 fill = {});

    int width() const { return width_; }
    int height() const { return height_; }
    bool empty() const { return width_ == 0 || height_ == 0; }

    // (x, y) with y = 0 the top row.
    Rgba8 at(int x, int y) const;
    void set(int x, int y, Rgba8 value);

    std::uint8_t* data() { return bytes_.data(); }
    const std::uint8_t* data() const { return bytes_.data(); }
    std::size_t byteCount() const { return bytes_.size(); }

    friend bool operator==(const Image&, const Image&) = default;

private:
    int width_ = 0;
    int height_ = 0;
    std::vector<std::uint8_t> bytes_; // width * height * 4, RGBA
};

} // namespace shadelab
