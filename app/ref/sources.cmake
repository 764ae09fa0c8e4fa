# Sources of the CPU reference pipeline, added to shadelab_lib (app/CMakeLists.txt).
target_sources(shadelab_lib PRIVATE)
