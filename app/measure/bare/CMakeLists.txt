# The start-up yardstick (measure_startup.sh): shadelab-bare draws the built-in scene with
# nothing but EGL, GLES 3 and libpng; shadelab-bare-inputs writes what shadelab would send to GL
# for it. Both land in build/, beside shadelab.
pkg_check_modules(GLESV2 REQUIRED IMPORTED_TARGET glesv2)

# Only libEGL, libGLESv2 and libpng: no shadelab library, no fmt, no glm. gl* are called
# directly, with the GLES headers' prototypes on (shadelab_gpu turns them off for its table).
add_executable(shadelab-bare bare_render.cpp)
target_link_libraries(shadelab-bare PRIVATE PkgConfig::EGL PkgConfig::GLESV2 PkgConfig::PNG shadelab_warnings)
set_target_properties(shadelab-bare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

add_executable(shadelab-bare-inputs bare_inputs.cpp)
target_link_libraries(shadelab-bare-inputs PRIVATE shadelab_gpu shadelab_warnings)
set_target_properties(shadelab-bare-inputs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
