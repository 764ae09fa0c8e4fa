# Sources of the CPU reference pipeline, the shadelab_ref library (app/CMakeLists.txt).
target_sources(shadelab_ref PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/vertex_processing.cpp
    ${CMAKE_CURRENT_LIST_DIR}/clipping.cpp
    ${CMAKE_CURRENT_LIST_DIR}/rasterizer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/texture_sampling.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reference_renderer.cpp
)
