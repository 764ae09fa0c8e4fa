#include "core/image_library.h"

#include "core/dynamic_library.h"

namespace shadelab {

// Defined where core/oiio_module.cpp is compiled into the binary itself (the fuzz target);
// null otherwise, and the module is opened instead.
extern "C" ImageLibrary* SHADELAB_IMAGE_LIBRARY_ENTRY() __attribute__((weak));

namespace {

ImageLibrary* loadImageLibrary() {
    if (&SHADELAB_IMAGE_LIBRARY_ENTRY != nullptr) return SHADELAB_IMAGE_LIBRARY_ENTRY();
    // Found through the binary's RUNPATH (the build folder's lib/shadelab, or the installed
    // one): CMakeLists.txt sets it for every program that links shadelab's core.
    return openModule<ImageLibrary>("libshadelab-oiio.so", "shadelab's image module",
                                    SHADELAB_IMAGE_LIBRARY_NAME);
}

} // namespace

ImageLibrary& imageLibrary() {
    static ImageLibrary* const library = loadImageLibrary(); // once; a failure retries next call
    return *library;
}

} // namespace shadelab
