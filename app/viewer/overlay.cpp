#include "viewer/overlay.h"

#include <iostream>

#include "compare/image_compare.h"
#include "core/error.h"
#include "core/text.h"
#include "gpu/program.h"
#include "gpu/shader_variant.h"
#include "plot/page.h"

namespace shadelab::viewer {

Overlay::~Overlay() {
    for (std::vector<Texture>* textures : {&labels_, &pictures_})
        for (Texture& texture : *textures)
            if (texture.name) gl_.DeleteTextures(1, &texture.name);
    if (program_) gl_.DeleteProgram(program_);
}

namespace {

double textWidth(const std::string& text, double size) {
    plot::CanvasTextExtents extents;
    std::string error;
    if (!plot::canvasLibrary().textExtents(text, size, plot::kChartFontFile, extents, error))
        throw Error("{}", error);
    return extents.xEnd;
}

} // namespace

// The text drawn by cairo at the band's size: white on the window's dark grey, about half the
// band high, in its middle. The scale's swatches, each with its steps, right-aligned, where the
// band has room for them beside the text.
Image Overlay::rasterise(const std::string& text, bool scale, int width, int height) const {
    plot::Page page(width, height, plot::CanvasKind::Raster);
    plot::Canvas& canvas = page.canvas();
    canvas.fillRectangle(0, 0, width, height, Rgba8{38, 38, 38, 255});
    const double size = height * 0.55, small = size * 0.8, baseline = height * 0.5 + size * 0.36;
    const Rgba8 light{240, 240, 240, 255};
    canvas.text(text, size * 0.5, baseline, size, light, false, 0.0, Rgba8{});
    if (!scale) return page.raster();
    std::vector<std::pair<Rgba8, std::string>> swatches;
    for (const HeatmapBand& band : kHeatmapBands)
        swatches.emplace_back(band.color, band.label);
    swatches.emplace_back(kHeatmapCoverageColor, "one only");
    double scaleWidth = 0.0;
    for (const auto& [color, label] : swatches)
        scaleWidth += size * 1.4 + textWidth(label, small);
    double x = width - size * 0.5 - scaleWidth;
    if (x < size * 1.5 + textWidth(text, size)) return page.raster(); // no room beside the text
    for (const auto& [color, label] : swatches) {
        canvas.fillRectangle(x, height * 0.5 - size * 0.35, x + size * 0.7,
                             height * 0.5 + size * 0.35, color);
        canvas.text(label, x + size * 0.9, baseline, small, light, false, 0.0, Rgba8{});
        x += size * 1.4 + textWidth(label, small);
    }
    return page.raster();
}

void Overlay::upload(Texture& texture, const Image& image) {
    if (!texture.name) gl_.GenTextures(1, &texture.name);
    gl_.BindTexture(GL_TEXTURE_2D, texture.name);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, image.width(), image.height(), 0, GL_RGBA,
                   GL_UNSIGNED_BYTE, image.data());
    texture.width = image.width();
    texture.height = image.height();
}

void Overlay::drawTexture(const Texture& texture, const WindowRect& rect) {
    if (!program_) {
        program_ = gpu::buildProgram(gl_, "label.vert", "label.frag", gpu::ShaderVariant{});
        sampler_ = gl_.GetUniformLocation(program_, "uLabel");
    }
    gl_.Viewport(rect.x, rect.y, rect.width, rect.height);
    gl_.Disable(GL_DEPTH_TEST);
    gl_.Disable(GL_BLEND);
    gl_.UseProgram(program_);
    gl_.ActiveTexture(GL_TEXTURE0);
    gl_.BindTexture(GL_TEXTURE_2D, texture.name);
    gl_.Uniform1i(sampler_, 0);
    gl_.BindVertexArray(0);
    gl_.DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
    gl_.check("drawing over the panes");
}

void Overlay::drawText(std::size_t slot, const std::string& text, const WindowRect& rect,
                       bool scale) {
    if (textFailed_ || rect.width <= 0 || rect.height <= 0) return;
    if (labels_.size() <= slot) labels_.resize(slot + 1);
    Texture& label = labels_[slot];
    if (label.text != text || label.scale != scale || label.width != rect.width ||
        label.height != rect.height) {
        try {
            upload(label, rasterise(text, scale, rect.width, rect.height));
        } catch (const Error& e) {
            std::cerr << "shadelab: view: labels: " << printable(e.what()) << "; drawing none"
                      << std::endl;
            textFailed_ = true;
            return;
        }
        label.text = text;
        label.scale = scale;
    }
    drawTexture(label, rect);
}

void Overlay::drawImage(std::size_t slot, const Image& image, std::uint64_t generation,
                        const WindowRect& rect) {
    if (pictures_.size() <= slot) pictures_.resize(slot + 1);
    Texture& picture = pictures_[slot];
    const std::string tag = std::to_string(generation);
    if (picture.text != tag || picture.width != image.width() || picture.height != image.height()) {
        upload(picture, image);
        picture.text = tag;
    }
    drawTexture(picture, rect);
}

} // namespace shadelab::viewer
