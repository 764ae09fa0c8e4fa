# shadelab's code, a library per part (docs/DESIGN.md, "Architecture"), each linking only the
# parts below it; tests/unit/layers_test.cpp holds the #includes to the same order:
#
#   core <- scene <- shading <- {gpu, ref, compare} <- {exact, choice} <- render <- {viewer, bench, suite} <- cli
#   core <- plot <- bench
#
# (compare needs only core; exact uses ref's colour output and texture sampling; plot, the
# charts and their drawing, needs only core.) Above cli: tools/ (programs: make_assets) and
# measure/ (measurement tools; they may use every part, and nothing links them).

# --- core: images, image files, files from strangers, atomic writes, text, the version --------
# The version and the git commit, written at every build (cmake/BuildInfo.cmake), rewritten only
# when they change.
set(build_info_source ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(shadelab_build_info_source
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${build_info_source}
            -DVERSION=${PROJECT_VERSION} -P ${PROJECT_SOURCE_DIR}/cmake/BuildInfo.cmake
    BYPRODUCTS ${build_info_source}
    VERBATIM)
add_library(shadelab_core STATIC
    core/image.cpp
    core/image_io.cpp
    core/image_library.cpp
    core/dynamic_library.cpp
    core/files.cpp
    core/inside.cpp
    core/json_read.cpp
    core/atomic_write.cpp
    core/suggest.cpp
    core/process_info.cpp
    core/csv.cpp
    core/shards.cpp
    core/statistics.cpp
    ${build_info_source})
add_dependencies(shadelab_core shadelab_build_info_source shadelab_oiio)
target_include_directories(shadelab_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Linked: libpng (every render writes a PNG). Not linked: OpenImageIO, in the module below.
target_link_libraries(shadelab_core PUBLIC glm::glm fmt::fmt nlohmann_json::nlohmann_json PRIVATE PkgConfig::PNG ${CMAKE_DL_LIBS}
                      shadelab_warnings)

# The image module, libshadelab-oiio.so: core/image_library.h over OpenImageIO, opened by the
# first call that needs it (textures, compare, heat maps, charts). It links nothing of shadelab.
add_library(shadelab_oiio MODULE core/oiio_module.cpp)
target_include_directories(shadelab_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_oiio PRIVATE PkgConfig::OIIO shadelab_warnings)
set_target_properties(shadelab_oiio PROPERTIES OUTPUT_NAME shadelab-oiio
                      LIBRARY_OUTPUT_DIRECTORY ${SHADELAB_MODULE_OUTPUT_DIR})

# --- scene: glTF -> Scene, normals, procedural meshes ------------------------------------------
add_library(shadelab_scene STATIC
    scene/scene.cpp
    scene/normals.cpp
    scene/subdivision.cpp
    scene/grid_chart.cpp
    scene/coarse_grid.cpp
    scene/mesh_patches.cpp
    scene/procedural.cpp
    scene/procedural_scene.cpp
    scene/builtin_scene.cpp
    scene/gltf_loader.cpp
    scene/gltf_accessors.cpp
    scene/gltf_scene_builder.cpp
    scene/gltf_schema.cpp
    scene/gltf_reader.cpp)
# Compiled on its own in a unity build: its text parameters are named `json`, which the
# `using nlohmann::json` of a file batched before it would shadow (-Wshadow).
set_source_files_properties(scene/gltf_reader.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_link_libraries(shadelab_scene PUBLIC shadelab_core TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json
                      PRIVATE meshoptimizer::meshoptimizer shadelab_warnings)

# --- shading: settings -> Frame, the lighting model in C++ -------------------------------------
add_library(shadelab_shading STATIC shading/frame.cpp shading/draw_plan.cpp shading/drawing_choice.cpp)
target_link_libraries(shadelab_shading PUBLIC shadelab_scene PRIVATE shadelab_warnings)

# --- gpu: GL through a function table, shader variants, the renderer, the contexts --------------
add_library(shadelab_gpu STATIC
    gpu/gl_api.cpp
    gpu/shader_variant.cpp
    gpu/program.cpp
    gpu/renderer.cpp
    gpu/platform/context.cpp
    gpu/platform/egl_context.cpp
    gpu/platform/glfw_api.cpp
    gpu/platform/glfw_window.cpp)
# EGL is linked (every render uses it). GLFW and OSMesa are opened by name when first used
# (gpu/platform/glfw_api.cpp, osmesa_context.cpp): only their headers here.
target_link_libraries(shadelab_gpu PUBLIC shadelab_shading PRIVATE shadelab_warnings PkgConfig::EGL)
target_include_directories(shadelab_gpu PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)
get_target_property(glfw_library glfw LOCATION)
shadelab_soname(SHADELAB_GLFW_SONAME ${glfw_library})
set_source_files_properties(gpu/platform/glfw_api.cpp PROPERTIES
    COMPILE_DEFINITIONS SHADELAB_GLFW_SONAME="${SHADELAB_GLFW_SONAME}")
# GLES 3 headers only: every GL call goes through gpu/gl_api.h's function table.
target_compile_definitions(shadelab_gpu PUBLIC GL_GLES_PROTOTYPES=0)
if(OSMESA_FOUND)
    target_sources(shadelab_gpu PRIVATE gpu/platform/osmesa_context.cpp)
    target_include_directories(shadelab_gpu PRIVATE ${OSMESA_INCLUDE_DIRS})
    find_library(osmesa_library NAMES OSMesa HINTS ${OSMESA_LIBRARY_DIRS} REQUIRED)
    shadelab_soname(SHADELAB_OSMESA_SONAME ${osmesa_library})
    set_source_files_properties(gpu/platform/osmesa_context.cpp PROPERTIES
        COMPILE_DEFINITIONS SHADELAB_OSMESA_SONAME="${SHADELAB_OSMESA_SONAME}")
    target_compile_definitions(shadelab_gpu PUBLIC SHADELAB_HAVE_OSMESA=1)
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
    ${PROJECT_SOURCE_DIR}/shaders/label.vert
    ${PROJECT_SOURCE_DIR}/shaders/label.frag
)
shadelab_embed_shaders(shadelab_gpu
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp
    FILES ${SHADELAB_SHADER_FILES})

# --- ref: the CPU reference pipeline (app/ref/ lists its own sources) ---------------------------
add_library(shadelab_ref STATIC)
include(${CMAKE_CURRENT_SOURCE_DIR}/ref/sources.cmake)
target_link_libraries(shadelab_ref PUBLIC shadelab_shading PRIVATE shadelab_warnings)

# --- compare: idiff's comparison, heatmaps, agreement -------------------------------------------
add_library(shadelab_compare STATIC compare/image_compare.cpp compare/agreement.cpp)
target_link_libraries(shadelab_compare PUBLIC shadelab_core PRIVATE shadelab_warnings)

# --- exact: ray-cast ground truth of analytic surfaces ------------------------------------------
add_library(shadelab_exact STATIC exact/exact_renderer.cpp exact/surfaces.cpp exact/teapot_intersector.cpp)
target_link_libraries(shadelab_exact PUBLIC shadelab_ref PRIVATE shadelab_warnings)

# --- choice: --mode auto's measured choice of a drawing per primitive (docs/auto.md) -------------
add_library(shadelab_choice STATIC choice/auto_choice.cpp choice/cost_file.cpp choice/cost_model.cpp choice/draw_work.cpp
    choice/predict.cpp choice/predict_refinement.cpp choice/triangle_bound.cpp choice/window_coverage.cpp
    choice/simplified_bound.cpp choice/chart_data.cpp choice/block_bound.cpp
    choice/light_terms.cpp choice/eye_mesh.cpp choice/patch_data.cpp choice/patch_bound.cpp
    choice/refine.cpp)
target_link_libraries(shadelab_choice PUBLIC shadelab_ref shadelab_compare PRIVATE shadelab_warnings)

# --- render: the one renderer interface and the backend registry --------------------------------
add_library(shadelab_render STATIC render/backend.cpp render/scene_renderer.cpp render/draw_scene.cpp)
target_link_libraries(shadelab_render PUBLIC shadelab_gpu shadelab_ref shadelab_exact shadelab_choice PRIVATE shadelab_warnings)

# --- viewer: the interactive window ---------------------------------------------------------------
add_library(shadelab_viewer STATIC viewer/auto_chooser.cpp viewer/keys.cpp viewer/overlay.cpp viewer/orbit_camera.cpp
    viewer/error_view.cpp viewer/panes.cpp viewer/wireframe.cpp viewer/viewer.cpp)
target_link_libraries(shadelab_viewer PUBLIC shadelab_gpu shadelab_choice PRIVATE shadelab_exact shadelab_compare shadelab_plot
    shadelab_warnings)
target_include_directories(shadelab_viewer PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)

# --- bench: the speed-for-accuracy matrix, its charts, contact sheet and report -----------------
add_library(shadelab_bench STATIC
    bench/accuracy.cpp
    bench/bench_matrix.cpp
    bench/bench_run.cpp
    bench/bench_table.cpp
    bench/bench_merge.cpp
    bench/exact_file.cpp
    bench/bench_figures.cpp
    bench/bench_report.cpp
    bench/calibrate.cpp
    bench/cost_fit.cpp
    bench/contact_sheet.cpp
    bench/progress.cpp)
# Eigen: the non-negative least squares of the cost model's fit (bench/cost_fit.cpp), header-only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
target_link_libraries(shadelab_bench PUBLIC shadelab_render shadelab_compare shadelab_choice shadelab_plot PRIVATE Eigen3::Eigen shadelab_warnings)

# --- plot: charts (layout, axis ticks), the drawing primitives on a page, the chart module ------
# Needs only core; bench draws its Pareto charts and contact sheet with it.
add_library(shadelab_plot STATIC plot/page.cpp plot/axis_ticks.cpp plot/chart.cpp plot/canvas_library.cpp)
target_link_libraries(shadelab_plot PUBLIC shadelab_core PRIVATE shadelab_warnings)
add_dependencies(shadelab_plot shadelab_cairo)

# The chart module, libshadelab-cairo.so: plot/canvas.h over cairo, opened by the first chart or
# page (and by info, for cairo's version), so render and --help never load cairo, fontconfig,
# freetype and pixman.
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo cairo-ft cairo-svg freetype2)
add_library(shadelab_cairo MODULE plot/cairo_module.cpp)
target_include_directories(shadelab_cairo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_cairo PRIVATE PkgConfig::CAIRO shadelab_warnings)
set_target_properties(shadelab_cairo PROPERTIES OUTPUT_NAME shadelab-cairo
                      LIBRARY_OUTPUT_DIRECTORY ${SHADELAB_MODULE_OUTPUT_DIR})

# --- suite: pixel-diff runs over a model corpus in long-lived workers (docs/suite.md) -------------
add_library(shadelab_suite STATIC
    suite/determinism.cpp
    suite/junit.cpp
    suite/suite_case.cpp
    suite/suite_file.cpp
    suite/patterns.cpp
    suite/expectations.cpp
    suite/results.cpp
    suite/run_record.cpp
    suite/worker_protocol.cpp
    suite/case_runner.cpp
    suite/worker_pool.cpp
    suite/shards.cpp
    suite/merge.cpp
    suite/append_file.cpp
    suite/stop_signals.cpp
    suite/attachments.cpp
    suite/report_html.cpp
    suite/suite_run.cpp)
# report.html's style and script, kept as files of their own (read beside report_html.cpp).
shadelab_embed_text(shadelab_suite
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/embedded_report_page.cpp
    HEADER suite/report_page.h NAMESPACE shadelab::suite
    FILES ${CMAKE_CURRENT_SOURCE_DIR}/suite/report_page.css ${CMAKE_CURRENT_SOURCE_DIR}/suite/report_page.js
    NAMES reportPageCss reportPageJs)
target_link_libraries(shadelab_suite PUBLIC shadelab_render shadelab_compare PRIVATE PkgConfig::RE2 shadelab_warnings)
# toml++ compiled into the one file that reads suites (its header-only form), rather than
# libtomlplusplus.so linked into every start of shadelab for the one command that reads TOML
# (docs/DESIGN.md, "Start-up"). The imported target's flags select the shared library, so only
# its headers are taken.
target_include_directories(shadelab_suite PRIVATE $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
set_source_files_properties(suite/suite_file.cpp PROPERTIES COMPILE_DEFINITIONS TOML_HEADER_ONLY=1)

# --- cli: the shadelab command and its subcommands ------------------------------------------------
add_library(shadelab_cli STATIC
    cli/usage.cpp
    cli/option_lists.cpp
    cli/command_line.cpp
    cli/completion.cpp
    cli/render_options.cpp
    cli/auto_drawing.cpp
    cli/render_command.cpp
    cli/compare_options.cpp
    cli/compare_command.cpp
    cli/diff_command.cpp
    cli/view_command.cpp
    cli/bench_command.cpp
    cli/calibrate_command.cpp
    cli/suite_command.cpp
    cli/info_command.cpp)
target_link_libraries(shadelab_cli PUBLIC shadelab_bench shadelab_viewer shadelab_choice shadelab_suite CLI11::CLI11 PRIVATE shadelab_warnings)
# info prints the version of tinygltf (header-only: the headers' version is the one in use).
set_source_files_properties(cli/info_command.cpp PROPERTIES
    COMPILE_DEFINITIONS SHADELAB_TINYGLTF_VERSION="${TinyGLTF_VERSION}")

add_executable(shadelab cli/main.cpp)
target_link_libraries(shadelab PRIVATE shadelab_cli shadelab_warnings)
# The binary lands at build/shadelab, where the README's commands call it.
set_target_properties(shadelab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# Writes assets/: the project's own models, so their origin is clear.
add_executable(shadelab-make-assets tools/make_assets.cpp)
target_link_libraries(shadelab-make-assets PRIVATE shadelab_scene shadelab_warnings)
set_target_properties(shadelab-make-assets PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

# The measurement tools (benchmarks, probes, the start-up yardstick): app/measure/CMakeLists.txt.
add_subdirectory(measure)
