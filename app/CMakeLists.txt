# shadelab's code: one library (everything but main) that the binary and the tests share.
add_library(shadelab_lib STATIC
    core/image.cpp
    core/image_io.cpp
    core/files.cpp
    core/atomic_write.cpp
    scene/scene.cpp
    scene/normals.cpp
    scene/procedural.cpp
    scene/procedural_scene.cpp
    scene/builtin_scene.cpp
    scene/gltf_loader.cpp
    scene/gltf_schema.cpp
    scene/gltf_reader.cpp
    shading/frame.cpp
    gpu/gl_api.cpp
    gpu/shader_variant.cpp
    gpu/program.cpp
    gpu/renderer.cpp
    gpu/platform/context.cpp
    gpu/platform/egl_context.cpp
    cli/render_options.cpp
    cli/render_command.cpp
    cli/compare_options.cpp
    cli/diff_command.cpp
    cli/compare_command.cpp
    cli/backends.cpp
    cli/choices.cpp
    cli/suggest.cpp
    cli/usage.cpp
    cli/info_command.cpp
    compare/image_compare.cpp
    compare/agreement.cpp
    bench/accuracy.cpp
    bench/bench_matrix.cpp
    bench/bench_run.cpp
    bench/bench_table.cpp
    bench/bench_figures.cpp
    bench/bench_report.cpp
    cli/bench_command.cpp
    exact/exact_renderer.cpp
    exact/surfaces.cpp
    exact/teapot_intersector.cpp
)
# The version and the git commit, written at every build (cmake/BuildInfo.cmake), rewritten only
# when they change.
set(build_info_source ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(shadelab_build_info_source
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_source}
            -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
    BYPRODUCTS ${build_info_source}
    VERBATIM)
add_library(shadelab_build_info STATIC ${build_info_source})
add_dependencies(shadelab_build_info shadelab_build_info_source)
target_include_directories(shadelab_build_info PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_lib PUBLIC shadelab_build_info)
# info prints the version of tinygltf (header-only: the headers' version is the one in use).
set_source_files_properties(cli/info_command.cpp PROPERTIES
    COMPILE_DEFINITIONS SHADELAB_TINYGLTF_VERSION="${TinyGLTF_VERSION}")

# The CPU reference pipeline (app/ref/) lists its own sources.
include(${CMAKE_CURRENT_SOURCE_DIR}/ref/sources.cmake)
target_include_directories(shadelab_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_lib
    PUBLIC glm::glm fmt::fmt CLI11::CLI11 nlohmann_json::nlohmann_json
    PRIVATE shadelab_warnings TinyGLTF::TinyGLTF PkgConfig::OIIO PkgConfig::EGL)
# GLES 3 headers only: every GL call goes through gpu/gl_api.h's function table.
target_compile_definitions(shadelab_lib PUBLIC GL_GLES_PROTOTYPES=0)
if(OSMESA_FOUND)
    target_sources(shadelab_lib PRIVATE gpu/platform/osmesa_context.cpp)
    target_link_libraries(shadelab_lib PRIVATE PkgConfig::OSMESA)
    target_compile_definitions(shadelab_lib PUBLIC SHADELAB_HAVE_OSMESA=1)
    message(STATUS "shadelab: OSMesa found, the osmesa backend is built")
else()
    message(STATUS "shadelab: OSMesa not found, only the egl backend is built")
endif()

set(SHADELAB_SHADER_FILES
    ${PROJECT_SOURCE_DIR}/shaders/lighting.glsl
    ${PROJECT_SOURCE_DIR}/shaders/surface.glsl
    ${PROJECT_SOURCE_DIR}/shaders/attributes.vert.glsl
    ${PROJECT_SOURCE_DIR}/shaders/interpolation.vert.glsl
    ${PROJECT_SOURCE_DIR}/shaders/interpolation.frag.glsl
    ${PROJECT_SOURCE_DIR}/shaders/flat.vert
    ${PROJECT_SOURCE_DIR}/shaders/flat.frag
    ${PROJECT_SOURCE_DIR}/shaders/gouraud.vert
    ${PROJECT_SOURCE_DIR}/shaders/gouraud.frag
    ${PROJECT_SOURCE_DIR}/shaders/phong.vert
    ${PROJECT_SOURCE_DIR}/shaders/phong.frag
    ${PROJECT_SOURCE_DIR}/shaders/wireframe.vert
    ${PROJECT_SOURCE_DIR}/shaders/wireframe.frag
)
shadelab_embed_shaders(shadelab_lib
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
    FILES ${SHADELAB_SHADER_FILES})

# The interactive viewer (`shadelab view`): a GLFW window drawing with the same Renderer.
target_sources(shadelab_lib PRIVATE
    gpu/platform/glfw_window.cpp
    viewer/keys.cpp
    viewer/orbit_camera.cpp
    viewer/wireframe.cpp
    viewer/viewer.cpp
    cli/view_command.cpp)
target_link_libraries(shadelab_lib PRIVATE glfw)

# The bench's drawing (`shadelab bench`): charts, contact sheets, the terminal progress bar.
target_sources(shadelab_lib PRIVATE
    bench/chart.cpp
    bench/contact_sheet.cpp
    bench/progress.cpp)

add_executable(shadelab cli/main.cpp)
target_link_libraries(shadelab PRIVATE shadelab_lib shadelab_warnings)
# The binary lands at build/shadelab, where the README's commands call it.
set_target_properties(shadelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Writes assets/: the project's own models, so their origin is clear.
add_executable(shadelab-make-assets tools/make_assets.cpp)
target_link_libraries(shadelab-make-assets PRIVATE shadelab_lib shadelab_warnings
    nlohmann_json::nlohmann_json)
set_target_properties(shadelab-make-assets PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Speed measurements (Google Benchmark): never run by the tests.
find_package(benchmark REQUIRED)
add_executable(shadelab-benchmarks bench/benchmarks.cpp)
target_link_libraries(shadelab-benchmarks PRIVATE shadelab_lib shadelab_warnings benchmark::benchmark PkgConfig::OIIO)
set_target_properties(shadelab-benchmarks PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
