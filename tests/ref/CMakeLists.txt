# Stage tests of the CPU reference pipeline (label unit: no GL) and its agreement with
# llvmpipe (label render).
add_executable(shadelab_ref_tests
    stage_tests.cpp
)
target_link_libraries(shadelab_ref_tests PRIVATE shadelab_lib shadelab_warnings GTest::gtest_main)
shadelab_add_gtest(shadelab_ref_tests unit)

add_executable(shadelab_ref_render_tests agreement_test.cpp)
target_link_libraries(shadelab_ref_render_tests PRIVATE shadelab_lib shadelab_warnings
    GTest::gtest_main)
target_compile_definitions(shadelab_ref_render_tests PRIVATE
    SHADELAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shadelab_add_gtest(shadelab_ref_render_tests render)

# Measures llvmpipe's rules (fill rule, sub-pixel snapping, unorm8 rounding); prints only.
add_executable(shadelab_llvmpipe_probe llvmpipe_probe.cpp)
target_link_libraries(shadelab_llvmpipe_probe PRIVATE shadelab_lib shadelab_warnings)

add_executable(shadelab_ref_bench ref_bench.cpp)
target_link_libraries(shadelab_ref_bench PRIVATE shadelab_lib shadelab_warnings)
