#include "viewer/labels.h"

#include <iostream>

#include "core/error.h"
#include "core/text.h"
#include "gpu/program.h"
#include "gpu/shader_variant.h"
#include "plot/page.h"

namespace shadelab::viewer {

LabelOverlay::~LabelOverlay() {
    for (Label& label : labels_)
        if (label.texture) gl_.DeleteTextures(1, &label.texture);
    if (program_) gl_.DeleteProgram(program_);
}

// The text drawn by cairo at the band's size: white on the window's dark grey, the text's height
// about half the band's, its baseline so that it sits in the middle.
void LabelOverlay::upload(Label& label, const std::string& text, const WindowRect& rect) {
    plot::Page page(rect.width, rect.height, plot::CanvasKind::Raster);
    page.canvas().fillRectangle(0, 0, rect.width, rect.height, Rgba8{38, 38, 38, 255});
    const double size = rect.height * 0.55;
    page.canvas().text(text, size * 0.5, rect.height * 0.5 + size * 0.36, size,
                       Rgba8{240, 240, 240, 255}, false, 0.0, Rgba8{});
    const Image image = page.raster();
    if (!label.texture) gl_.GenTextures(1, &label.texture);
    gl_.BindTexture(GL_TEXTURE_2D, label.texture);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, image.width(), image.height(), 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, image.data());
    label.text = text;
    label.width = rect.width;
    label.height = rect.height;
}

void LabelOverlay::draw(std::size_t slot, const std::string& text, const WindowRect& rect) {
    if (failed_ || rect.width <= 0 || rect.height <= 0) return;
    if (labels_.size() <= slot) labels_.resize(slot + 1);
    Label& label = labels_[slot];
    try {
        if (!program_) {
            program_ = gpu::buildProgram(gl_, "label.vert", "label.frag", gpu::ShaderVariant{});
            sampler_ = gl_.GetUniformLocation(program_, "uLabel");
        }
        if (label.text != text || label.width != rect.width || label.height != rect.height)
            upload(label, text, rect);
    } catch (const Error& e) {
        std::cerr << "shadelab: view: labels: " << printable(e.what()) << "; drawing none"
                  << std::endl;
        failed_ = true;
        return;
    }
    gl_.Viewport(rect.x, rect.y, rect.width, rect.height);
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Disable(GL_BLEND);
    gl_.UseProgram(program_);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, label.texture);
    gl_.Uniform1i(sampler_, 0);
    gl_.BindVertexArray(0);
    gl_.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl_.check("drawing a label");
}

} // namespace shadelab::viewer
