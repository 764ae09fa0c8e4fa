#pragma once
// What the viewer draws over its panes, in the window itself: the labels, each line rasterised by
// the chart library (plot/page.h, cairo: the font the bench's charts use), and pictures made on
// the CPU (E's heat maps). Each is a texture drawn as a rectangle filling its place, one texel a
// pixel, uploaded again only when it changes.
#include <cstdint>
#include <string>
#include <vector>

#include "core/image.h"
#include "gpu/gl_api.h"
#include "viewer/panes.h"

namespace shadelab::viewer {

class Overlay {
public:
    explicit Overlay(const gpu::GlApi& gl) : gl_(gl) {}
    ~Overlay();
    Overlay(const Overlay&) = delete;
    Overlay& operator=(const Overlay&) = delete;

    // Label `slot`: `text`, light on dark, over `rect`; with `scale`, the heat map's colours and
    // their steps at its right end (compare's kHeatmapBands). When the chart library cannot be
    // loaded it says why once on stderr and draws no label after: the window goes on.
    void drawText(std::size_t slot, const std::string& text, const WindowRect& rect,
                  bool scale = false);
    // Picture `slot`: `image` (rows top to bottom, its size rect's) over `rect`, uploaded again
    // when `generation` changes.
    void drawImage(std::size_t slot, const Image& image, std::uint64_t generation,
                   const WindowRect& rect);

private:
    struct Texture {
        std::string text; // a label's, or a picture's generation
        bool scale = false;
        int width = 0, height = 0;
        GLuint name = 0;
    };
    void upload(Texture& texture, const Image& image);
    void drawTexture(const Texture& texture, const WindowRect& rect);
    Image rasterise(const std::string& text, bool scale, int width, int height) const;

    const gpu::GlApi& gl_;
    std::vector<Texture> labels_, pictures_;
    GLuint program_ = 0;
    GLint sampler_ = -1;
    bool textFailed_ = false;
};

} // namespace shadelab::viewer
