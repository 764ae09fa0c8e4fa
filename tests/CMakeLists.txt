# Tests, labelled by what they need, a folder a label (docs/testing.md says where a new test goes):
#   unit   no GL at all
#   render draws through a headless backend (EGL / OSMesa on llvmpipe)
#   cli    runs the shadelab binary as a user would
include(GoogleTest)
find_package(ZLIB REQUIRED) # tests/support/hostile_gltf.h deflates its huge PNGs

# A gtest binary is one ctest test (named after the binary; its output names a failing case,
# and `--gtest_filter` picks cases), unless -DSHADELAB_TEST_PER_CASE=ON makes every case its own
# ctest test. Before issue 18 each process start cost about half a second here (the libraries
# OpenImageIO pulls in), and the suites hold about 400 cases: per case they took 482 s of CI's
# 955 s of ctest, as one process per binary 29 s (a clean clone's .ci/run: 21 min 9 s before,
# 17 min 21 s after). A test binary now starts in about 0.01 s, plus GL's start where it draws.
function(shadelab_add_gtest target label)
    cmake_parse_arguments(PARSE_ARGV 2 arg "" "" "PROPERTIES")
    if(SHADELAB_TEST_PER_CASE)
        gtest_discover_tests(${target} PROPERTIES LABELS ${label} ${arg_PROPERTIES} DISCOVERY_TIMEOUT 60)
    else()
        add_test(NAME ${target} COMMAND ${target})
        set_tests_properties(${target} PROPERTIES LABELS ${label} TIMEOUT 900 ${arg_PROPERTIES})
    endif()
endfunction()

# The unit tests (label unit), a binary per part of app/ (app/CMakeLists.txt), each linking only
# that part's library: a part that reaches past its layer fails to link here. A test that needs
# two parts is in the higher part's binary; docs/testing.md says where a new test goes.
# shadelab_unit_test_binaries builds them all (tests/sanitize/run_sanitized.sh).
add_custom_target(shadelab_unit_test_binaries)
function(shadelab_add_unit_tests part)
    set(target shadelab_unit_${part})
    add_executable(${target} ${ARGN})
    target_link_libraries(${target} PRIVATE shadelab_${part} shadelab_warnings GTest::gtest_main)
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    shadelab_add_gtest(${target} unit)
    add_dependencies(shadelab_unit_test_binaries ${target})
endfunction()

shadelab_add_unit_tests(core
    unit/atomic_write_test.cpp
    unit/dynamic_library_test.cpp
    unit/image_io_test.cpp
    unit/inside_test.cpp
    unit/process_info_test.cpp
    unit/layers_test.cpp) # reads app/ as text: it links nothing of the parts it checks
target_compile_definitions(shadelab_unit_core PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}") # layers_test

# Links OpenImageIO itself (its PNG writer is the reference of encodePng's bytes): apart, so the
# other unit tests start without it.
add_executable(shadelab_png_bytes_tests unit/png_bytes_test.cpp)
target_link_libraries(shadelab_png_bytes_tests PRIVATE shadelab_core shadelab_warnings GTest::gtest_main PkgConfig::OIIO)
shadelab_add_gtest(shadelab_png_bytes_tests unit)
add_dependencies(shadelab_unit_test_binaries shadelab_png_bytes_tests)

shadelab_add_unit_tests(scene
    unit/loader_test.cpp
    unit/hostile_loader_test.cpp
    unit/gltf_schema_test.cpp
    unit/normals_test.cpp
    unit/subdivision_test.cpp
    unit/coarse_grid_test.cpp
    unit/mesh_patches_test.cpp
    unit/procedural_test.cpp)
target_link_libraries(shadelab_unit_scene PRIVATE ZLIB::ZLIB) # support/hostile_gltf.h deflates

shadelab_add_unit_tests(shading unit/matrices_test.cpp)
shadelab_add_unit_tests(choice unit/patch_data_test.cpp)
shadelab_add_unit_tests(gpu unit/shader_variant_test.cpp unit/gl_driver_test.cpp)
# The reference pipeline's stages alone (ref_stage_test), and the draw plan with ref's halves.
shadelab_add_unit_tests(ref unit/ref_stage_test.cpp unit/draw_plan_test.cpp)
shadelab_add_unit_tests(compare unit/image_compare_test.cpp)
shadelab_add_unit_tests(plot unit/plot_test.cpp)
shadelab_add_unit_tests(viewer unit/viewer_test.cpp)
shadelab_add_unit_tests(bench
    unit/bench_accuracy_test.cpp
    unit/bench_matrix_test.cpp
    unit/bench_shard_test.cpp
    unit/contact_sheet_test.cpp
    unit/cost_model_test.cpp) # the cost model's fit is bench's (bench/cost_fit.h)
shadelab_add_unit_tests(suite unit/suite_test.cpp)
shadelab_add_unit_tests(cli unit/command_line_test.cpp unit/completion_test.cpp)

# Draws through a headless backend (label render): the renderers, GL errors, subdivision's
# refinement (choice), and the reference's agreement with llvmpipe (ref_agreement_test).
add_executable(shadelab_render_tests render/render_test.cpp render/gl_errors_test.cpp render/scene_renderer_test.cpp
               render/subdivision_render_test.cpp render/ref_agreement_test.cpp)
target_link_libraries(shadelab_render_tests PRIVATE shadelab_render shadelab_choice shadelab_warnings GTest::gtest_main)
target_include_directories(shadelab_render_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(shadelab_render_tests PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shadelab_add_gtest(shadelab_render_tests render)

add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS cli TIMEOUT 300)

# The lists the docs keep by hand (labels, layers, usage.md's synopses) held to the build.
add_test(NAME docs COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(docs PROPERTIES LABELS cli TIMEOUT 60)

# What cmake --install and the .deb hold (tests/package): quick, in every run. Installing the
# .deb into a fresh Debian root takes minutes, root and the network: label fresh-root, only with
# -DSHADELAB_FRESH_ROOT_TESTS=ON (docs/install.md).
if(SHADELAB_MAN_PAGES)
    add_test(NAME package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/package_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(package PROPERTIES LABELS package TIMEOUT 300)
endif()
if(SHADELAB_FRESH_ROOT_TESTS)
    add_test(NAME fresh_root COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/fresh_root_test.sh ${PROJECT_BINARY_DIR})
    set_tests_properties(fresh_root PROPERTIES LABELS fresh-root TIMEOUT 3600 RUN_SERIAL TRUE)
endif()
# docs/suite.md's scheduler recipes, run as the doc shows them (label scheduler, only with
# -DSHADELAB_SCHEDULER_TESTS=ON): the GitLab CI one by gitlab-ci-local from npm, the Slurm one
# on a one-node cluster the test starts as root. Each runs the shipped suite 3 times.
if(SHADELAB_SCHEDULER_TESTS)
    set(scheduler_tests ${CMAKE_CURRENT_SOURCE_DIR}/suite/scheduler)
    add_test(NAME scheduler_gitlab_ci_local COMMAND ${scheduler_tests}/gitlab_ci_local_test.sh
             $<TARGET_FILE:shadelab> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
    add_test(NAME scheduler_slurm COMMAND ${scheduler_tests}/slurm_test.sh $<TARGET_FILE:shadelab>
             ${PROJECT_SOURCE_DIR})
    set_tests_properties(scheduler_gitlab_ci_local scheduler_slurm PROPERTIES LABELS scheduler
                         TIMEOUT 1200 RUN_SERIAL TRUE)
endif()

# The C++ of app/ and tests/ as Debian 12's clang-format 14 writes it (label format; about 2 s
# here), with its negative control.
add_test(NAME format COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/format/format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(format PROPERTIES LABELS format TIMEOUT 120)

# Hostile inputs, written by the tests' own generator (tests/support/hostile_gltf.h), and a
# peak-memory meter: the memory test (label cli) holds each to docs/hostile.md's bound; the
# fuzzer starts from the small ones.
add_executable(shadelab_hostile_files support/write_hostile_files.cpp)
target_include_directories(shadelab_hostile_files PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(shadelab_hostile_files PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB)
set_target_properties(shadelab_hostile_files PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_executable(shadelab_peak_rss memory/peak_rss.cpp)
set_target_properties(shadelab_peak_rss PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
add_test(NAME memory COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory/memory_test.sh $<TARGET_FILE:shadelab>
         $<TARGET_FILE:shadelab_peak_rss> $<TARGET_FILE:shadelab_hostile_files> ${PROJECT_SOURCE_DIR})
set_tests_properties(memory PROPERTIES LABELS cli TIMEOUT 300)
# Time linear in a glTF's size (label cli; about a minute here): 10^4, 10^5 and 10^6 nodes,
# samplers, accessors and materials, the time per element compared within the run, the peak
# held to docs/hostile.md's bound.
add_test(NAME gltf_scaling COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/memory/scaling_test.sh $<TARGET_FILE:shadelab>
         $<TARGET_FILE:shadelab_peak_rss>)
set_tests_properties(gltf_scaling PROPERTIES LABELS cli TIMEOUT 600)

# GPU against the CPU reference (label pixel): tests/pixel/pixel_test.cpp.
add_executable(shadelab_pixel_tests pixel/pixel_test.cpp)
target_link_libraries(shadelab_pixel_tests PRIVATE shadelab_render shadelab_gpu shadelab_ref shadelab_compare shadelab_warnings GTest::gtest)
target_compile_definitions(shadelab_pixel_tests PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shadelab_add_gtest(shadelab_pixel_tests pixel)

# The exact ray-cast backend against the lighting equation, geometry and the reference (label
# exact, no GL): tests/exact/exact_test.cpp.
add_executable(shadelab_exact_tests exact/exact_test.cpp)
target_link_libraries(shadelab_exact_tests PRIVATE shadelab_exact shadelab_warnings GTest::gtest_main)
shadelab_add_gtest(shadelab_exact_tests exact)

# The interactive viewer under its own Xvfb, driven by real X key events (label window).
add_test(NAME window COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/window/window_test.sh
         $<TARGET_FILE:shadelab> ${PROJECT_SOURCE_DIR})
set_tests_properties(window PROPERTIES LABELS window TIMEOUT 120)

# Every glTF file of Debian's assimp-testmodels through `render` (label corpus).
add_test(NAME corpus COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/corpus/corpus_test.sh $<TARGET_FILE:shadelab>)
set_tests_properties(corpus PROPERTIES LABELS corpus TIMEOUT 600)

# `shadelab suite run/list` (label suite): exit codes, baseline/skips/flakes, crash and timeout
# containment, SIGTERM and --resume, goldens, agreement with compare, the shipped suite.
add_test(NAME suite COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/suite_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(suite PROPERTIES LABELS suite TIMEOUT 300)
# The shipped suite (tests/suite/shipped.toml, 132 cases, egl against cpu) and its strict
# negative control, as CI runs a suite (label suite; about 2 s here).
add_test(NAME suite_shipped COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/shipped_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_shipped PROPERTIES LABELS suite TIMEOUT 180)
# Sharding (label suite; about 30 s here): the shipped suite's shards by --shard/--fraction
# partition it, GNU parallel runs them and suite merge equals the unsharded run, --durations
# balances the shards, merge's and run's refusals, --resume of another shard.
add_test(NAME suite_shards COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/shard_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_shards PROPERTIES LABELS suite TIMEOUT 300)
# JUnit XML (label suite; about 5 s here): suite run's junit.xml and suite junit read back by
# Debian's python3-junitparser, every status, hostile names, --limit and --template.
add_test(NAME suite_junit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/junit_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_junit PROPERTIES LABELS suite TIMEOUT 180)
# report.html (label suite; about 20 s here): suite run, merge and report write it, and Debian's
# chromium, headless, opens it as a person does: counts, filters, a failing case's three images,
# the magnifier, a stranger's markup left inert, 1,000 cases (tests/suite/report_browser.py).
add_test(NAME suite_report COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/report_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(suite_report PROPERTIES LABELS suite TIMEOUT 300)
# Files from strangers in CI (label suite): shard folders, run folders, --out, baselines, skips,
# flakes, suites and bench.json files written to lead outside, crash, hang or exhaust; nothing
# outside changes, refusals are one line, the largest inputs' peak memory is bounded.
add_test(NAME suite_hostile COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/suite/hostile_test.sh $<TARGET_FILE:shadelab>
         $<TARGET_FILE:shadelab_peak_rss>)
set_tests_properties(suite_hostile PROPERTIES LABELS suite TIMEOUT 300)

# Numerical extremes on egl, osmesa and the reference (label extremes): tests/extremes/.
add_executable(shadelab_extremes_tests extremes/extremes_test.cpp)
target_link_libraries(shadelab_extremes_tests PRIVATE shadelab_gpu shadelab_ref shadelab_compare shadelab_warnings GTest::gtest
                      nlohmann_json::nlohmann_json ZLIB::ZLIB) # support/: glTF files in memory
target_include_directories(shadelab_extremes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(shadelab_extremes_tests PRIVATE SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shadelab_add_gtest(shadelab_extremes_tests extremes)

# libFuzzer over glTF loading, built with clang in a folder of its own (label fuzz): a fixed seed
# and a fixed number of inputs from a corpus rebuilt each run, so a commit gets the same verdict
# every time (about 20 s of fuzzing here). The hour of random fuzzing is fuzz_long (label long,
# -DSHADELAB_LONG_TESTS=ON), which the README's test command does not run.
add_test(NAME fuzz COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
         ${PROJECT_BINARY_DIR}/fuzz --runs 50000)
set_tests_properties(fuzz PROPERTIES LABELS fuzz TIMEOUT 900)
if(SHADELAB_LONG_TESTS)
    add_test(NAME fuzz_long COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${PROJECT_SOURCE_DIR}
             ${PROJECT_BINARY_DIR}/fuzz-long --seconds ${SHADELAB_FUZZ_SECONDS})
    math(EXPR fuzz_long_timeout "${SHADELAB_FUZZ_SECONDS} + 900")
    set_tests_properties(fuzz_long PROPERTIES LABELS long TIMEOUT ${fuzz_long_timeout})
endif()

# The unit, corpus and extremes tests again under AddressSanitizer + UBSan, in a build folder
# of their own (label sanitize).
add_test(NAME sanitize COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/run_sanitized.sh
         ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/sanitize)
# The longest test by far (a build and three suites, 580-680 s in CI here): a high COST makes ctest start it
# first, so the other tests run beside it instead of it running alone at the end.
set_tests_properties(sanitize PROPERTIES LABELS sanitize TIMEOUT 2400 COST 1000)

# `shadelab bench --quick` once (the bench_quick fixture), then checks on what it wrote: the
# files, the orderings the lecture predicts, a deterministic exact image (label bench).
add_test(NAME bench_quick COMMAND $<TARGET_FILE:shadelab> bench --quick --no-progress
         --out ${CMAKE_CURRENT_BINARY_DIR}/bench-quick)
set_tests_properties(bench_quick PROPERTIES LABELS bench TIMEOUT 300 FIXTURES_SETUP bench_output)
add_executable(shadelab_bench_tests bench/bench_test.cpp)
target_link_libraries(shadelab_bench_tests PRIVATE shadelab_bench shadelab_warnings GTest::gtest_main)
target_include_directories(shadelab_bench_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
shadelab_add_gtest(shadelab_bench_tests bench
    PROPERTIES FIXTURES_REQUIRED bench_output
               ENVIRONMENT SHADELAB_BENCH_DIR=${CMAKE_CURRENT_BINARY_DIR}/bench-quick)
add_test(NAME bench_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_cli_test.sh $<TARGET_FILE:shadelab>
         ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_cli PROPERTIES LABELS bench TIMEOUT 300)
# Sharding (label bench; about 45 s here): GNU parallel measures three shards of a small matrix
# with a shared --exact-dir, bench --merge equals the unsharded run in any order and keeps each
# row's shard, the report compares frame times only within a shard, --durations; the refusals.
add_test(NAME bench_shards COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench/shard_test.sh $<TARGET_FILE:shadelab>)
set_tests_properties(bench_shards PROPERTIES LABELS bench TIMEOUT 300)

# The start-up yardstick stays a yardstick: shadelab-bare, fed by shadelab-bare-inputs, must
# write the very PNG `shadelab render` writes at both sizes (and differ from its flat image).
# One timed round is printed, never asserted: speed lives in the measurement, not in tests.
add_test(NAME startup_yardstick COMMAND ${PROJECT_SOURCE_DIR}/app/measure/bare/measure_startup.sh
         ${PROJECT_BINARY_DIR} 1)
set_tests_properties(startup_yardstick PROPERTIES LABELS bench TIMEOUT 300)

# --mode auto held to its budget by measurements of its own (label auto): a subset of the matrix
# of scenes, budgets, sizes, cameras and backends in CI; the whole matrix (SHADELAB_AUTO_MATRIX=
# full) is auto_matrix, label long (-DSHADELAB_LONG_TESTS=ON), which the README's command leaves out.
add_executable(shadelab_auto_tests auto/auto_test.cpp)
target_link_libraries(shadelab_auto_tests PRIVATE shadelab_bench shadelab_warnings GTest::gtest_main)
target_include_directories(shadelab_auto_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(shadelab_auto_tests PRIVATE SHADELAB_BINARY="$<TARGET_FILE:shadelab>") # --json, --explain
add_dependencies(shadelab_auto_tests shadelab)
shadelab_add_gtest(shadelab_auto_tests auto)
if(SHADELAB_LONG_TESTS)
    add_test(NAME auto_matrix COMMAND shadelab_auto_tests --gtest_filter=Cases/*)
    set_tests_properties(auto_matrix PROPERTIES LABELS long ENVIRONMENT SHADELAB_AUTO_MATRIX=full TIMEOUT 3600)
endif()
