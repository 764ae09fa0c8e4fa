# cpack (cmake --build build --target package): build/shadelab_VERSION_ARCH.deb, installing what
# cmake/Install.cmake installs under /usr. Its dependencies are dpkg-shlibdeps' reading of every
# ELF file it installs (the program and its two modules) plus, by hand, what shadelab opens
# itself or through Mesa and GLFW, which no ELF header names.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME shadelab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "the shadelab developers")
set(CPACK_PACKAGE_CONTACT "shadelab developers <shadelab@users.noreply.github.com>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "flat, Gouraud and Phong shading rendered on Mesa, measured and tested")
set(CPACK_PACKAGE_DESCRIPTION
    "shadelab renders glTF 2.0 models with the lecture's flat, Gouraud and Phong shaders (GLSL ES 3.00)
headless through Mesa (EGL or OSMesa), compares the images against an independent CPU
reference pipeline with idiff's thresholds, chooses per primitive the cheapest drawing within
an error budget (--mode auto), measures the speed-for-accuracy trade (bench), and shows a
model in a window whose keys switch the shading mode (view).")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT) # shadelab_0.1.0_amd64.deb, Debian's name
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Opened with dlopen, so in no ELF header:
#   libosmesa6        --backend osmesa (gpu/platform/osmesa_context.cpp)
#   libglfw3          view (gpu/platform/glfw_api.cpp); GLFW in turn opens libEGL and libGLESv2
#   libgles2          GLFW's OpenGL ES context through EGL
#   libgl1-mesa-dri   Mesa's drivers: llvmpipe, which libEGL's Mesa vendor loads
#   fonts-dejavu-core DejaVuSans.ttf, read by bench's charts and contact sheet
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6, libglfw3, libgles2, libgl1-mesa-dri, fonts-dejavu-core")
# The tests' and the viewer's X tools are for development, not for running shadelab; zink
# (info's egl:zink) runs on lavapipe, Mesa's Vulkan driver, which llvmpipe does not need.
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "xvfb, mesa-vulkan-drivers")
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR})
include(CPack)
