#include "ref/texture_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace shadelab::ref {
namespace {

constexpr int kNearest = 0x2600, kLinear = 0x2601;
constexpr int kNearestMipmapNearest = 0x2700, kLinearMipmapNearest = 0x2701;
constexpr int kNearestMipmapLinear = 0x2702, kLinearMipmapLinear = 0x2703;
constexpr int kRepeat = 0x2901, kClampToEdge = 0x812F, kMirroredRepeat = 0x8370;

bool isMipmapFilter(int f) {
    return f == kNearestMipmapNearest || f == kLinearMipmapNearest || f == kNearestMipmapLinear ||
           f == kLinearMipmapLinear;
}

// One texel channel of the next level: the source sampled bilinearly at the destination
// texel's centre, as Mesa's blit-based glGenerateMipmap does (exactly the 2x2 box for an even
// source size; odd sizes weigh three source texels unevenly).
void sampleAxis(int destination, int sourceSize, int destinationSize, int& i0, int& i1,
                double& weight1) {
    const double center =
        (destination + 0.5) * static_cast<double>(sourceSize) / destinationSize - 0.5;
    i0 = static_cast<int>(std::floor(center));
    weight1 = center - i0;
    i1 = std::min(i0 + 1, sourceSize - 1);
    i0 = std::max(i0, 0);
}

std::uint8_t unorm8(double value) {
    return static_cast<std::uint8_t>(std::nearbyint(std::clamp(value, 0.0, 1.0) * 255.0));
}

} // namespace

MipLevel levelZero(const Image& image) {
    MipLevel level;
    level.width = image.width();
    level.height = image.height();
    level.texels.resize(static_cast<std::size_t>(image.width()) * image.height());
    for (int y = 0; y < image.height(); ++y)
        for (int x = 0; x < image.width(); ++x)
            level.texels[static_cast<std::size_t>(y) * image.width() + x] = image.at(x, y);
    return level;
}

std::vector<MipLevel> buildMipChain(const Image& image) {
    std::vector<MipLevel> levels{levelZero(image)};
    while (levels.back().width > 1 || levels.back().height > 1) {
        const MipLevel& source = levels.back();
        MipLevel next;
        next.width = std::max(1, source.width / 2);
        next.height = std::max(1, source.height / 2);
        next.texels.resize(static_cast<std::size_t>(next.width) * next.height);
        for (int y = 0; y < next.height; ++y) {
            int y0, y1;
            double wy;
            sampleAxis(y, source.height, next.height, y0, y1, wy);
            for (int x = 0; x < next.width; ++x) {
                int x0, x1;
                double wx;
                sampleAxis(x, source.width, next.width, x0, x1, wx);
                const Rgba8 t[4] = {source.at(x0, y0), source.at(x1, y0), source.at(x0, y1),
                                    source.at(x1, y1)};
                const auto channel = [&](auto member) {
                    const double top = (1 - wx) * (t[0].*member) + wx * (t[1].*member);
                    const double bottom = (1 - wx) * (t[2].*member) + wx * (t[3].*member);
                    return unorm8(((1 - wy) * top + wy * bottom) / 255.0);
                };
                next.texels[static_cast<std::size_t>(y) * next.width + x] = Rgba8{
                    channel(&Rgba8::r), channel(&Rgba8::g), channel(&Rgba8::b), channel(&Rgba8::a)};
            }
        }
        levels.push_back(std::move(next));
    }
    return levels;
}

int wrapTexel(int index, int size, int wrapMode) {
    if (wrapMode == kClampToEdge) return std::clamp(index, 0, size - 1);
    if (wrapMode == kMirroredRepeat) {
        // GL: mirror((i mod 2size) - size), then size - 1 - that.
        int m = index % (2 * size);
        if (m < 0) m += 2 * size;
        m -= size;
        const int mirrored = m >= 0 ? m : -(1 + m);
        return size - 1 - mirrored;
    }
    int r = index % size; // REPEAT
    return r < 0 ? r + size : r;
}

bool SamplerState::mipmapped() const { return isMipmapFilter(minFilter); }

SamplerState resolveSampler(const Sampler& sampler) {
    const auto isWrap = [](int w) {
        return w == kRepeat || w == kClampToEdge || w == kMirroredRepeat;
    };
    SamplerState state;
    state.minFilter = (isMipmapFilter(sampler.minFilter) || sampler.minFilter == kNearest ||
                       sampler.minFilter == kLinear)
                          ? sampler.minFilter
                          : kLinearMipmapLinear;
    state.magFilter = sampler.magFilter == kNearest ? kNearest : kLinear;
    state.wrapS = isWrap(sampler.wrapS) ? sampler.wrapS : kRepeat;
    state.wrapT = isWrap(sampler.wrapT) ? sampler.wrapT : kRepeat;
    return state;
}

TextureSampler::TextureSampler(const Image& image, const Sampler& sampler, LodRule lod)
    : state_(resolveSampler(sampler)), lod_(lod) {
    // Only a mipmap filter samples below level 0 (glGenerateMipmap runs only then).
    if (state_.mipmapped())
        levels_ = buildMipChain(image);
    else
        levels_.push_back(levelZero(image));
}

namespace {
// Mesa's util_fast_log2 (u_math.h): the exponent, and log2(1 + m / 256) for the 23-bit mantissa
// rounded to 8 bits (its table), in float.
template <typename T> T softpipeLog2(T rho) {
    if (!(rho > T(0))) return -std::numeric_limits<T>::infinity();
    if (!std::isfinite(rho)) return std::numeric_limits<T>::infinity();
    std::uint32_t bits = 0;
    const float x = static_cast<float>(rho);
    std::memcpy(&bits, &x, sizeof bits);
    const int exponent = static_cast<int>((bits >> 23) & 0xFF) - 127;
    const std::uint32_t index = ((bits & 0x7FFFFF) + (1u << 14)) >> 15; // 0 to 256
    const float mantissa = static_cast<float>(std::log2(1.0 + index / 256.0));
    return static_cast<T>(static_cast<float>(exponent) + mantissa);
}
} // namespace

template <typename T> T TextureSampler::levelOfDetail(T dsdx, T dtdx, T dsdy, T dtdy) const {
    const T width = static_cast<T>(levels_[0].width), height = static_cast<T>(levels_[0].height);
    const T dudx = dsdx * width, dvdx = dtdx * height, dudy = dsdy * width, dvdy = dtdy * height;
    if (lod_ == LodRule::Softpipe)
        return softpipeLog2(
            std::max({std::abs(dudx), std::abs(dudy), std::abs(dvdx), std::abs(dvdy)}));
    // llvmpipe (measured against the GPU, docs/reference.md): rho^2 = the larger squared
    // length, lambda = log2(rho^2) / 2 with a log2 that is exact at powers of two and linear in
    // the mantissa between them (lp_build_fast_log2). GL's exact log2 was 2 steps off on 0.05%
    // of a mipmapped plane's pixels; this is never more than 1.
    const T rho2 = std::max(dudx * dudx + dvdx * dvdx, dudy * dudy + dvdy * dvdy);
    if (!(rho2 > T(0))) return -std::numeric_limits<T>::infinity();
    int exponent = 0;
    const T mantissa = std::frexp(rho2, &exponent) * T(2); // [1, 2)
    return T(0.5) * (static_cast<T>(exponent - 1) + (mantissa - T(1)));
}

template <typename T>
glm::vec<4, T> TextureSampler::sampleLevel(const MipLevel& level, T s, T t, int filter) const {
    const auto texel = [&](int x, int y) {
        const Rgba8 c = level.at(wrapTexel(x, level.width, state_.wrapS),
                                 wrapTexel(y, level.height, state_.wrapT));
        return glm::vec<4, T>(c.r, c.g, c.b, c.a) / T(255);
    };
    const T u = s * static_cast<T>(level.width), v = t * static_cast<T>(level.height);
    if (filter == kNearest) {
        return texel(static_cast<int>(std::floor(u)), static_cast<int>(std::floor(v)));
    }
    const T u0 = std::floor(u - T(0.5)), v0 = std::floor(v - T(0.5));
    const T alpha = u - T(0.5) - u0, beta = v - T(0.5) - v0;
    const int i0 = static_cast<int>(u0), j0 = static_cast<int>(v0);
    const glm::vec<4, T> bottom = glm::mix(texel(i0, j0), texel(i0 + 1, j0), alpha);
    const glm::vec<4, T> top = glm::mix(texel(i0, j0 + 1), texel(i0 + 1, j0 + 1), alpha);
    return glm::mix(bottom, top, beta);
}

template <typename T> glm::vec<4, T> TextureSampler::sample(T s, T t, T lambda) const {
    // GL leaves a NaN coordinate undefined; llvmpipe samples it as 0, each coordinate on its own
    // (measured: NaN in s, in t or in both draws what 0 there draws, on egl and osmesa, in all
    // three modes; tests/extremes, file_texcoords_nan).
    if (std::isnan(s)) s = T(0);
    if (std::isnan(t)) t = T(0);
    // Magnification where lambda <= 0 (c = 0: GL's rule for a LINEAR mag filter, and the
    // filters glTF gives are handled the same way).
    if (!(lambda > T(0))) return sampleLevel(levels_[0], s, t, state_.magFilter);
    const int q = static_cast<int>(levels_.size()) - 1;
    switch (state_.minFilter) {
    case kNearest:
    case kLinear:
        return sampleLevel(levels_[0], s, t, state_.minFilter);
    case kNearestMipmapNearest:
    case kLinearMipmapNearest: {
        const int d = std::clamp(static_cast<int>(std::ceil(lambda + T(0.5))) - 1, 0, q);
        return sampleLevel(levels_[d], s, t,
                           state_.minFilter == kNearestMipmapNearest ? kNearest : kLinear);
    }
    default: {
        const int filter = state_.minFilter == kNearestMipmapLinear ? kNearest : kLinear;
        if (lambda >= static_cast<T>(q)) return sampleLevel(levels_[q], s, t, filter);
        const int d1 = static_cast<int>(std::floor(lambda));
        const T fraction = lambda - static_cast<T>(d1);
        return glm::mix(sampleLevel(levels_[d1], s, t, filter),
                        sampleLevel(levels_[d1 + 1], s, t, filter), fraction);
    }
    }
}

template double TextureSampler::levelOfDetail<double>(double, double, double, double) const;
template float TextureSampler::levelOfDetail<float>(float, float, float, float) const;
template glm::dvec4 TextureSampler::sample<double>(double, double, double) const;
template glm::vec4 TextureSampler::sample<float>(float, float, float) const;

} // namespace shadelab::ref
