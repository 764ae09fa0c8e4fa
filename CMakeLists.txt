cmake_minimum_required(VERSION 3.25)
project(shadelab VERSION 0.1.0 LANGUAGES C CXX)
# Unity builds, 8 sources a batch (CMake's CMAKE_UNITY_BUILD): the headers every part includes
# (fmt, nlohmann-json, CLI11, glm, GoogleTest) are parsed once a batch instead of once a file, which
# CI's 20 minutes need (docs/DESIGN.md, "Unity builds"); the sanitizer's and the fuzzer's builds
# follow. -DCMAKE_UNITY_BUILD=OFF builds file by file.
if(NOT DEFINED CMAKE_UNITY_BUILD)
    set(CMAKE_UNITY_BUILD ON)
endif()
set(CMAKE_UNITY_BUILD_BATCH_SIZE 8 CACHE STRING "Sources compiled together in a unity build")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# CMake's switch for the tests (CTest's convention): OFF builds the tool without GoogleTest or
# Google Benchmark (no tests, no shadelab-benchmarks).
option(BUILD_TESTING "Build the tests and the benchmarks (GoogleTest, Google Benchmark)" ON)
option(SHADELAB_WERROR "Treat compiler warnings as errors" OFF)
option(SHADELAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# Tests too long for every CI run (label long, off by default; docs/DESIGN.md "Tests"): an hour
# of random fuzzing.
option(SHADELAB_LONG_TESTS "Add the long tests (label long): random fuzzing for an hour, --mode auto's whole test matrix" OFF)
set(SHADELAB_FUZZ_SECONDS 3600 CACHE STRING "How long the long fuzz test fuzzes, in seconds")
# The Debian package installed with apt into a fresh debootstrap'ed root (label fresh-root):
# minutes, root and the network, so off by default (docs/install.md).
option(SHADELAB_FRESH_ROOT_TESTS "Add the test that installs the .deb into a fresh Debian 12 root (label fresh-root)" OFF)
# docs/suite.md's GitLab CI and Slurm recipes run by gitlab-ci-local and on a one-node Slurm
# (label scheduler): npm's registry, apt, root and minutes, so off by default (docs/testing.md).
option(SHADELAB_SCHEDULER_TESTS "Add the tests of the scheduler recipes (label scheduler)" OFF)
# ctest runs each gtest binary as one test; ON registers every gtest case as a test of its own
# (`ctest -R Loader`), at a process start per case (tests/CMakeLists.txt).
option(SHADELAB_TEST_PER_CASE "Register every gtest case as its own ctest test" OFF)

# --- dependencies: Debian 12 packages only (cmake/debian-packages.txt) -------------------------
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
# --mode auto's fewer triangles on meshes from files (scene/mesh_patches)
find_package(meshoptimizer REQUIRED)
# OpenImageIO through pkg-config: Debian's CMake config insists on its command-line tools
# (openimageio-tools, which pulls in Qt) being installed.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# PNG encoding of rendered frames, without OpenImageIO (docs/DESIGN.md, "Start-up").
pkg_check_modules(PNG REQUIRED IMPORTED_TARGET libpng)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(glfw3 REQUIRED)
find_package(tomlplusplus REQUIRED) # suite files (app/suite/)
pkg_check_modules(RE2 REQUIRED IMPORTED_TARGET re2) # --skips and --flakes (app/suite/patterns.cpp)
if(BUILD_TESTING)
    find_package(GTest REQUIRED)
endif()
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
# OSMesa left Mesa in 25.1: the backend is built only where the library is found.
pkg_check_modules(OSMESA IMPORTED_TARGET osmesa)

include(cmake/Warnings.cmake)
include(cmake/EmbedShaders.cmake)
include(cmake/EmbedText.cmake)
include(cmake/Soname.cmake)

# shadelab's own modules (libshadelab-oiio.so), opened at run time: every program of the build
# finds them through its RUNPATH (core/dynamic_library.cpp).
set(SHADELAB_MODULE_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/shadelab)
list(APPEND CMAKE_BUILD_RPATH ${SHADELAB_MODULE_OUTPUT_DIR})

add_subdirectory(app)

# cmake --install and the Debian package (docs/install.md).
include(cmake/Install.cmake)
include(cmake/Package.cmake)

if(BUILD_TESTING)
    enable_testing()
    add_subdirectory(tests)
endif()

# The libFuzzer target (clang only; tests/fuzz/run_fuzz.sh builds it in a build folder of its own,
# beside shadelab_hostile_files, which writes its seeds: tests/CMakeLists.txt).
option(SHADELAB_FUZZ "Build the libFuzzer targets over glTF loading and the files CI hands shadelab (needs clang)" OFF)
if(SHADELAB_FUZZ)
    # The image module is compiled in (core/image_library.cpp then uses it without dlopen).
    # core/inside.cpp for atomic_write.cpp's FileSet::stageInside, core/json_read.cpp for
    # gltf_reader.cpp's jsonNestingDepth.
    add_executable(shadelab_fuzz_gltf tests/fuzz/fuzz_gltf.cpp app/scene/gltf_loader.cpp
        app/scene/gltf_accessors.cpp app/scene/gltf_scene_builder.cpp
        app/scene/scene.cpp app/core/image.cpp app/core/image_io.cpp app/core/files.cpp app/core/atomic_write.cpp
        app/core/inside.cpp app/core/json_read.cpp app/core/image_library.cpp app/core/oiio_module.cpp
        app/core/dynamic_library.cpp app/scene/gltf_schema.cpp app/scene/gltf_reader.cpp)
    target_include_directories(shadelab_fuzz_gltf PRIVATE app)
    target_compile_options(shadelab_fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(shadelab_fuzz_gltf PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(shadelab_fuzz_gltf PRIVATE glm::glm fmt::fmt TinyGLTF::TinyGLTF
                          nlohmann_json::nlohmann_json PkgConfig::OIIO PkgConfig::PNG ${CMAKE_DL_LIBS})
    set_target_properties(shadelab_fuzz_gltf PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})

    # The files CI jobs from strangers hand shadelab (tests/fuzz/fuzz_ci_inputs.cpp): suite files,
    # expectations, CSV, results.csv, run.json and report.json. The suite part's readers need a
    # few files of the parts below, and no GL library or renderer: backend names
    # (render/backend.cpp), procedural specs (scene/procedural_scene.cpp, whose meshes need
    # scene/procedural.cpp and scene/scene.cpp), thresholds and CompareResult
    # (compare/image_compare.cpp: its image module is opened only to compare images, never here),
    # mode names (shading/frame.cpp). No bench.json: bench_table.cpp needs bench_run.cpp, which
    # draws through render::SceneRenderer.
    add_executable(shadelab_fuzz_ci_inputs tests/fuzz/fuzz_ci_inputs.cpp
        app/suite/suite_file.cpp app/suite/suite_case.cpp app/suite/patterns.cpp app/suite/expectations.cpp
        app/suite/results.cpp app/suite/run_record.cpp app/suite/attachments.cpp app/suite/worker_protocol.cpp
        app/core/csv.cpp app/core/files.cpp app/core/inside.cpp app/core/json_read.cpp
        app/core/process_info.cpp app/core/shards.cpp app/core/statistics.cpp app/core/suggest.cpp app/core/image.cpp
        ${PROJECT_BINARY_DIR}/app/build_info.cpp
        app/core/image_library.cpp app/core/dynamic_library.cpp app/compare/image_compare.cpp app/shading/frame.cpp
        app/render/backend.cpp app/scene/procedural_scene.cpp app/scene/procedural.cpp app/scene/scene.cpp)
    add_dependencies(shadelab_fuzz_ci_inputs shadelab_build_info_source)
    target_include_directories(shadelab_fuzz_ci_inputs PRIVATE app
        $<TARGET_PROPERTY:tomlplusplus::tomlplusplus,INTERFACE_INCLUDE_DIRECTORIES>)
    set_source_files_properties(app/suite/suite_file.cpp TARGET_DIRECTORY shadelab_fuzz_ci_inputs PROPERTIES
        COMPILE_DEFINITIONS TOML_HEADER_ONLY=1)
    target_compile_options(shadelab_fuzz_ci_inputs PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(shadelab_fuzz_ci_inputs PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(shadelab_fuzz_ci_inputs PRIVATE glm::glm fmt::fmt nlohmann_json::nlohmann_json PkgConfig::RE2
                          ${CMAKE_DL_LIBS})
    set_target_properties(shadelab_fuzz_ci_inputs PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
