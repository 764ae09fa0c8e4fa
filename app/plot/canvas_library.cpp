#include "plot/canvas.h"

#include "core/dynamic_library.h"

namespace shadelab::plot {
namespace {

CanvasLibrary* loadCanvasLibrary() {
    // Beside libshadelab-oiio.so, found the same way (core/image_library.cpp).
    return openModule<CanvasLibrary>("libshadelab-cairo.so", "shadelab's chart module",
                                     SHADELAB_CANVAS_LIBRARY_NAME);
}

} // namespace

CanvasLibrary& canvasLibrary() {
    static CanvasLibrary* const library = loadCanvasLibrary(); // once; a failure retries next call
    return *library;
}

} // namespace shadelab::plot
