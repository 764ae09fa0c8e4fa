// libshadelab-cairo.so: plot/canvas.h over cairo. It links cairo and FreeType only; the
// font is the file shadelab names (FreeType opens it), not whatever fontconfig would choose.
#include <cairo-ft.h>
#include <cairo-svg.h>
#include <cairo.h>
#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>

#include "plot/canvas.h"

namespace shadelab::plot {
namespace {

void setColor(cairo_t* cr, Rgba8 c) {
    cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0);
}

// One FreeType face per font file for the process (cairo keeps a reference for every font
// face it makes from it).
class Fonts {
public:
    cairo_font_face_t* face(const char* path, std::string& error) {
        const std::lock_guard lock(mutex_);
        if (!library_ && FT_Init_FreeType(&library_) != 0) {
            error = "FreeType cannot start";
            library_ = nullptr;
            return nullptr;
        }
        const auto found = faces_.find(path);
        if (found != faces_.end()) return found->second;
        FT_Face ftFace = nullptr;
        if (FT_New_Face(library_, path, 0, &ftFace) != 0) {
            error = std::string(path) + ": FreeType cannot read this font";
            return nullptr;
        }
        cairo_font_face_t* face = cairo_ft_font_face_create_for_ft_face(ftFace, 0);
        if (cairo_font_face_status(face) != CAIRO_STATUS_SUCCESS) {
            error = std::string(path) + ": " + cairo_status_to_string(cairo_font_face_status(face));
            return nullptr;
        }
        return faces_[path] = face;
    }

private:
    std::mutex mutex_;
    FT_Library library_ = nullptr;
    std::map<std::string, cairo_font_face_t*> faces_;
};

Fonts& fonts() {
    static Fonts instance;
    return instance;
}

cairo_status_t appendToString(void* closure, const unsigned char* data, unsigned int length) {
    static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
    return CAIRO_STATUS_SUCCESS;
}

class CairoCanvas final : public Canvas {
public:
    CairoCanvas(int width, int height, CanvasKind kind, cairo_font_face_t* face)
        : width_(width), height_(height), kind_(kind) {
        surface_ = kind == CanvasKind::Svg
                       ? cairo_svg_surface_create_for_stream(appendToString, &svg_, width, height)
                       : cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
        if (kind == CanvasKind::Svg) {
            cairo_svg_surface_restrict_to_version(surface_, CAIRO_SVG_VERSION_1_1);
            // Pixels, as the PNG has them (cairo's default unit is the point: 4/3 larger).
            cairo_svg_surface_set_document_unit(surface_, CAIRO_SVG_UNIT_PX);
        }
        cr_ = cairo_create(surface_);
        cairo_set_font_face(cr_, face);
        cairo_set_source_rgb(cr_, 1, 1, 1);
        cairo_paint(cr_);
    }
    ~CairoCanvas() override {
        cairo_destroy(cr_);
        cairo_surface_destroy(surface_);
    }
    bool ok(std::string& error) const {
        if (cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS &&
            cairo_status(cr_) == CAIRO_STATUS_SUCCESS)
            return true;
        error = std::string("cairo: ") +
                cairo_status_to_string(cairo_surface_status(surface_) != CAIRO_STATUS_SUCCESS
                                           ? cairo_surface_status(surface_)
                                           : cairo_status(cr_));
        return false;
    }

    void line(double x0, double y0, double x1, double y1, double width, Rgba8 color,
              const std::vector<double>& dashes) override {
        cairo_move_to(cr_, x0, y0);
        cairo_line_to(cr_, x1, y1);
        cairo_set_line_width(cr_, width);
        cairo_set_line_cap(cr_, CAIRO_LINE_CAP_BUTT);
        cairo_set_dash(cr_, dashes.data(), static_cast<int>(dashes.size()), 0.0);
        setColor(cr_, color);
        cairo_stroke(cr_);
        cairo_set_dash(cr_, nullptr, 0, 0.0);
    }
    void fillRectangle(double x0, double y0, double x1, double y1, Rgba8 color) override {
        cairo_rectangle(cr_, x0, y0, x1 - x0, y1 - y0);
        setColor(cr_, color);
        cairo_fill(cr_);
    }
    void polygon(const std::vector<double>& xy, Rgba8 fill, Rgba8 outline,
                 double outlineWidth) override {
        if (xy.size() < 6) return;
        cairo_move_to(cr_, xy[0], xy[1]);
        for (std::size_t i = 2; i + 1 < xy.size(); i += 2)
            cairo_line_to(cr_, xy[i], xy[i + 1]);
        cairo_close_path(cr_);
        fillAndOutline(fill, outline, outlineWidth);
    }
    void circle(double x, double y, double radius, Rgba8 fill, Rgba8 outline,
                double outlineWidth) override {
        cairo_new_sub_path(cr_);
        cairo_arc(cr_, x, y, radius, 0.0, 2.0 * M_PI);
        fillAndOutline(fill, outline, outlineWidth);
    }
    void text(const std::string& text, double x, double y, double size, Rgba8 color, bool vertical,
              double haloWidth, Rgba8 halo) override {
        cairo_save(cr_);
        cairo_set_font_size(cr_, size);
        cairo_translate(cr_, x, y);
        if (vertical) cairo_rotate(cr_, -M_PI / 2.0);
        cairo_move_to(cr_, 0, 0);
        if (haloWidth > 0.0) {
            cairo_text_path(cr_, text.c_str());
            cairo_set_line_width(cr_, 2.0 * haloWidth);
            cairo_set_line_join(cr_, CAIRO_LINE_JOIN_ROUND);
            setColor(cr_, halo);
            cairo_stroke(cr_);
            cairo_move_to(cr_, 0, 0);
        }
        setColor(cr_, color);
        cairo_show_text(cr_, text.c_str());
        cairo_restore(cr_);
    }
    void image(const std::uint8_t* rgba, int width, int height, double x, double y,
               double drawWidth, double drawHeight) override {
        if (width <= 0 || height <= 0 || drawWidth <= 0 || drawHeight <= 0) return;
        cairo_surface_t* source = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
        cairo_surface_flush(source);
        unsigned char* data = cairo_image_surface_get_data(source);
        const int stride = cairo_image_surface_get_stride(source);
        for (int row = 0; row < height; ++row) { // RGBA8 -> premultiplied native-endian ARGB32
            auto* out =
                reinterpret_cast<std::uint32_t*>(data + static_cast<std::size_t>(row) * stride);
            const std::uint8_t* in = rgba + static_cast<std::size_t>(row) * width * 4;
            for (int column = 0; column < width; ++column, in += 4) {
                const std::uint32_t a = in[3];
                const auto premultiplied = [a](std::uint32_t c) { return (c * a + 127) / 255; };
                out[column] = a << 24 | premultiplied(in[0]) << 16 | premultiplied(in[1]) << 8 |
                              premultiplied(in[2]);
            }
        }
        cairo_surface_mark_dirty(source);
        cairo_save(cr_);
        cairo_rectangle(cr_, x, y, drawWidth, drawHeight);
        cairo_clip(cr_);
        cairo_translate(cr_, x, y);
        cairo_scale(cr_, drawWidth / width, drawHeight / height);
        cairo_set_source_surface(cr_, source, 0, 0);
        const bool enlarging = drawWidth >= width && drawHeight >= height;
        cairo_pattern_set_filter(cairo_get_source(cr_),
                                 enlarging ? CAIRO_FILTER_NEAREST : CAIRO_FILTER_GOOD);
        cairo_paint(cr_);
        cairo_restore(cr_);
        cairo_surface_destroy(source);
    }

    bool finish(std::vector<std::uint8_t>& pixels, std::string& svg, std::string& error) override {
        if (!ok(error)) return false;
        cairo_surface_flush(surface_);
        if (kind_ == CanvasKind::Svg) {
            cairo_surface_finish(surface_);
            if (!ok(error)) return false;
            svg = std::move(svg_);
            // cairo numbers its surfaces process-wide: the page's group would be surface1 in one
            // process and surface6 in the next. Named "page" (where nothing refers to it), the
            // same chart is the same document (bench --from redraws byte for byte).
            const std::string open = "<g id=\"surface";
            if (const std::size_t at = svg.find(open); at != std::string::npos) {
                const std::size_t end = svg.find('"', at + open.size());
                const std::string id = svg.substr(at + 7, end - at - 7); // surfaceN
                if (end != std::string::npos && svg.find("#" + id + "\"") == std::string::npos)
                    svg.replace(at, end - at + 1, "<g id=\"page\"");
            }
            return true;
        }
        pixels.resize(static_cast<std::size_t>(width_) * height_ * 4);
        const unsigned char* data = cairo_image_surface_get_data(surface_);
        const int stride = cairo_image_surface_get_stride(surface_);
        for (int row = 0; row < height_; ++row) { // premultiplied ARGB32 -> RGBA8
            const auto* in = reinterpret_cast<const std::uint32_t*>(
                data + static_cast<std::size_t>(row) * stride);
            std::uint8_t* out = pixels.data() + static_cast<std::size_t>(row) * width_ * 4;
            for (int column = 0; column < width_; ++column, out += 4) {
                const std::uint32_t p = in[column], a = p >> 24;
                const auto straight = [a](std::uint32_t c) {
                    return static_cast<std::uint8_t>(
                        a == 0 ? 0 : std::min<std::uint32_t>(255, (c * 255 + a / 2) / a));
                };
                out[0] = straight(p >> 16 & 0xff), out[1] = straight(p >> 8 & 0xff),
                out[2] = straight(p & 0xff);
                out[3] = static_cast<std::uint8_t>(a);
            }
        }
        return true;
    }

private:
    void fillAndOutline(Rgba8 fill, Rgba8 outline, double outlineWidth) {
        setColor(cr_, fill);
        if (outlineWidth > 0.0) {
            cairo_fill_preserve(cr_);
            cairo_set_line_width(cr_, outlineWidth);
            cairo_set_dash(cr_, nullptr, 0, 0.0);
            setColor(cr_, outline);
            cairo_stroke(cr_);
        } else {
            cairo_fill(cr_);
        }
    }

    int width_, height_;
    CanvasKind kind_;
    std::string svg_;
    cairo_surface_t* surface_ = nullptr;
    cairo_t* cr_ = nullptr;
};

class CairoLibrary final : public CanvasLibrary {
public:
    std::string version() const override { return cairo_version_string(); }

    std::unique_ptr<Canvas> create(int width, int height, CanvasKind kind, const char* fontFile,
                                   std::string& error) override {
        if (width <= 0 || height <= 0 || width > 32767 || height > 32767) {
            error = "cairo: a page of " + std::to_string(width) + "x" + std::to_string(height) +
                    " pixels";
            return nullptr;
        }
        cairo_font_face_t* face = fonts().face(fontFile, error);
        if (!face) return nullptr;
        auto canvas = std::make_unique<CairoCanvas>(width, height, kind, face);
        if (!canvas->ok(error)) return nullptr;
        return canvas;
    }

    bool textExtents(const std::string& text, double size, const char* fontFile,
                     CanvasTextExtents& out, std::string& error) override {
        cairo_font_face_t* face = fonts().face(fontFile, error);
        if (!face) return false;
        cairo_matrix_t fontMatrix, identity;
        cairo_matrix_init_scale(&fontMatrix, size, size);
        cairo_matrix_init_identity(&identity);
        cairo_font_options_t* options = cairo_font_options_create();
        cairo_scaled_font_t* font = cairo_scaled_font_create(face, &fontMatrix, &identity, options);
        cairo_text_extents_t extents;
        cairo_scaled_font_text_extents(font, text.c_str(), &extents);
        const cairo_status_t status = cairo_scaled_font_status(font);
        cairo_scaled_font_destroy(font);
        cairo_font_options_destroy(options);
        if (status != CAIRO_STATUS_SUCCESS) {
            error = std::string("cairo: ") + cairo_status_to_string(status);
            return false;
        }
        out = {extents.x_bearing, extents.x_bearing + extents.width, extents.y_bearing,
               extents.y_bearing + extents.height};
        return true;
    }
};

} // namespace
} // namespace shadelab::plot

extern "C" shadelab::plot::CanvasLibrary* SHADELAB_CANVAS_LIBRARY_ENTRY() {
    static shadelab::plot::CairoLibrary library;
    return &library;
}
