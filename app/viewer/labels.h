#pragma once
// Text in the window itself (the panes' labels): each line rasterised by the chart library
// (plot/page.h, cairo: the font the bench's charts use) into a texture, drawn as a rectangle
// filling its band. A label is rasterised again only when its text or its size changes.
#include <string>
#include <vector>

#include "gpu/gl_api.h"
#include "viewer/panes.h"

namespace shadelab::viewer {

class LabelOverlay {
public:
    explicit LabelOverlay(const gpu::GlApi& gl) : gl_(gl) {}
    ~LabelOverlay();
    LabelOverlay(const LabelOverlay&) = delete;
    LabelOverlay& operator=(const LabelOverlay&) = delete;

    // Label `slot` with `text`, light on dark, over `rect`. When the chart library cannot be
    // loaded it says why once on stderr and draws nothing after: the window goes on.
    void draw(std::size_t slot, const std::string& text, const WindowRect& rect);

private:
    struct Label {
        std::string text;
        int width = 0, height = 0;
        GLuint texture = 0;
    };
    void upload(Label& label, const std::string& text, const WindowRect& rect);

    const gpu::GlApi& gl_;
    std::vector<Label> labels_;
    GLuint program_ = 0;
    GLint sampler_ = -1;
    bool failed_ = false;
};

} // namespace shadelab::viewer
