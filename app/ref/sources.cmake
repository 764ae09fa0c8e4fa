# Sources of the CPU reference pipeline, added to shadelab_lib (app/CMakeLists.txt).
target_sources(shadelab_lib PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/vertex_processing.cpp
    ${CMAKE_CURRENT_LIST_DIR}/clipping.cpp
    ${CMAKE_CURRENT_LIST_DIR}/rasterizer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/texture_sampling.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reference_renderer.cpp
)
