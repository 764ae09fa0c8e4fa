#pragma once
// Stage 7, texture sampling as GL ES 3 specifies it (section 8.14) on a GL_RGBA8 texture:
// NEAREST / LINEAR, the mipmap filters, REPEAT / CLAMP_TO_EDGE / MIRRORED_REPEAT, and the
// level of detail from the derivatives of one 2x2 pixel quad (llvmpipe: one LOD per quad).
// The mip chain is built as Mesa's glGenerateMipmap does on llvmpipe: each level is a
// bilinear blit of the one above, which for even sizes is the 2x2 box average, rounded to
// unorm8 (docs/reference.md).
// Does not model: anisotropic filtering, LOD bias and min/max LOD clamps, base and max levels
// (the whole chain is used), sRGB decoding (texels are used as stored, texel / 255), textures
// other than 2D GL_RGBA8 (no cube maps, 3D or array textures, compressed formats, depth
// compare), border colours; an untextured draw does no texture work.
#include <vector>

#include "core/image.h"
#include "scene/scene.h"

namespace shadelab::ref {

struct MipLevel {
    int width = 0, height = 0;
    std::vector<Rgba8> texels; // row 0 is t = 0: the Image's top row, as textureFor uploads
    Rgba8 at(int x, int y) const { return texels[static_cast<std::size_t>(y) * width + x]; }
};

// The image as level 0, unchanged.
MipLevel levelZero(const Image& image);
// Level 0 and, down to 1x1, each next level floor(size / 2) (at least 1).
std::vector<MipLevel> buildMipChain(const Image& image);

// A texel index wrapped by a GL wrap mode (GL ES 3.0, 8.14.2).
int wrapTexel(int index, int size, int wrapMode);

// The filters and wraps gpu::Renderer::textureFor sets from a glTF sampler.
struct SamplerState {
    int minFilter, magFilter, wrapS, wrapT;
    bool mipmapped() const;
};
SamplerState resolveSampler(const Sampler& sampler);

// Whose rule the level of detail follows: GL leaves rho's approximation to the implementation
// (ES 3.0, 8.14.1: any function between max(|du|, |dv|) and |du| + |dv| per axis), and Mesa's
// software drivers pick differently.
//  - Llvmpipe: rho^2 = the larger squared length of the two derivative vectors, lambda =
//    log2(rho^2) / 2 with a log2 exact at powers of two and linear in the mantissa between them
//    (gallivm's lp_build_fast_log2).
//  - Softpipe: rho = the largest of |du/dx|, |du/dy|, |dv/dx|, |dv/dy| (sp_tex_sample.c's
//    compute_lambda_2d), lambda = util_fast_log2(rho): the float's exponent plus log2 of its
//    mantissa rounded to 8 bits.
enum class LodRule { Llvmpipe, Softpipe };

class TextureSampler {
public:
    TextureSampler(const Image& image, const Sampler& sampler, LodRule lod = LodRule::Llvmpipe);

    // The level of detail from the derivatives of (s, t) in texture coordinates (not texels),
    // by the sampler's LodRule.
    template <typename T> T levelOfDetail(T dsdx, T dtdx, T dsdy, T dtdy) const;

    // texture(sampler, (s, t)) at level of detail lambda.
    template <typename T> glm::vec<4, T> sample(T s, T t, T lambda) const;

    const std::vector<MipLevel>& levels() const { return levels_; }

private:
    template <typename T>
    glm::vec<4, T> sampleLevel(const MipLevel& level, T s, T t, int filter) const;

    SamplerState state_;
    LodRule lod_;
    std::vector<MipLevel> levels_;
};

} // namespace shadelab::ref
