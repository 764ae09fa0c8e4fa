# measure/: shadelab's measurement tools, in one place. They time or probe shadelab and print
# what they find; none is a test (speed lives here, never in a timed test) and nothing links
# them. They sit above cli in the layers (app/CMakeLists.txt): each may use any part.
#
#   shadelab-benchmarks          benchmarks.cpp: warm frames, PNG encoding, the prediction
#                                (Google Benchmark)
#   shadelab-ref-bench           ref_bench.cpp: the reference (double, float, one thread)
#                                against llvmpipe on the 64x32 Phong sphere (docs/usage.md)
#   shadelab-llvmpipe-probe      llvmpipe_probe.cpp: llvmpipe's fill rule, sub-pixel snapping
#                                and unorm8 rounding, which the reference matches
#                                (docs/reference.md)
#   shadelab-exact-measure       exact_measure.cpp: the exact backend's timings and convergence
#                                (docs/exact.md)
#   bare/                        the start-up yardstick: shadelab-bare and shadelab-bare-inputs,
#                                measure_startup.sh (its test: startup_yardstick) and
#                                measure_view.sh against glmark2
#   measure_auto_drag.sh         --mode auto's smoothness while dragging (docs/auto.md)
#   measure_auto_verify.sh       --mode auto's prediction verified over a sweep of cells
#                                (docs/auto.md "Fewer triangles")
#   measure_bench_shards.sh      the bench's matrix in N shards (docs/usage.md)
#   measure_shard_balance.sh     the suite's shards' balance (docs/suite.md)
#   measure_suite_speed.sh       suite run against compare over the same cases (docs/suite.md)
#
# The programs land in build/, beside shadelab. Only the yardstick is built without the tests
# (its test runs in every build); the others come with them (BUILD_TESTING).

add_subdirectory(bare)

if(BUILD_TESTING)
    find_package(benchmark REQUIRED)
    add_executable(shadelab-benchmarks benchmarks.cpp)
    # It times OpenImageIO's own PNG writer against encodePng's: linked here, not in shadelab.
    target_link_libraries(shadelab-benchmarks PRIVATE shadelab_bench shadelab_warnings benchmark::benchmark
                          PkgConfig::OIIO)

    add_executable(shadelab-ref-bench ref_bench.cpp)
    target_link_libraries(shadelab-ref-bench PRIVATE shadelab_gpu shadelab_ref shadelab_warnings)

    add_executable(shadelab-llvmpipe-probe llvmpipe_probe.cpp)
    target_link_libraries(shadelab-llvmpipe-probe PRIVATE shadelab_gpu shadelab_warnings)

    add_executable(shadelab-exact-measure exact_measure.cpp)
    target_link_libraries(shadelab-exact-measure PRIVATE shadelab_exact shadelab_warnings)

    set_target_properties(shadelab-benchmarks shadelab-ref-bench shadelab-llvmpipe-probe shadelab-exact-measure
                          PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()
