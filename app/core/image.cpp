#include "core/image.h"

#include <cassert>

#include "core/error.h"

namespace shadelab {

void checkImageSize(int width, int height, const std::string& what) {
    if (width > kMaxImageSide || height > kMaxImageSide)
        throw Error("{} {}x{}: larger than shadelab's limit of {} pixels a side", what, width,
                    height, kMaxImageSide);
    if (static_cast<long long>(width) * height > kMaxImagePixels)
        throw Error("{} {}x{}: {} pixels, more than shadelab's limit of {} (8192x8192)", what,
                    width, height, static_cast<long long>(width) * height, kMaxImagePixels);
}

Image::Image(int width, int height, Rgba8 fill)
    : width_(width), height_(height), bytes_(static_cast<std::size_t>(width) * height * 4) {
    for (std::size_t i = 0; i < bytes_.size(); i += 4) {
        bytes_[i + 0] = fill.r;
        bytes_[i + 1] = fill.g;
        bytes_[i + 2] = fill.b;
        bytes_[i + 3] = fill.a;
    }
}

Rgba8 Image::at(int x, int y) const {
    assert(x >= 0 && x < width_ && y >= 0 && y < height_);
    const std::uint8_t* p = &bytes_[(static_cast<std::size_t>(y) * width_ + x) * 4];
    return {p[0], p[1], p[2], p[3]};
}

void Image::set(int x, int y, Rgba8 value) {
    assert(x >= 0 && x < width_ && y >= 0 && y < height_);
    std::uint8_t* p = &bytes_[(static_cast<std::size_t>(y) * width_ + x) * 4];
    p[0] = value.r;
    p[1] = value.g;
    p[2] = value.b;
    p[3] = value.a;
}

} // namespace shadelab
