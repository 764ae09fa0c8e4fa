# Builds the GLSL files in shaders/ into the binary, so shadelab runs from any directory.
# Each file becomes one entry {name, text} of a table in a generated C++ source; editing a
# shader re-runs the generation.
function(shadelab_embed_shaders target)
    set(options)
    set(one OUTPUT)
    set(multi FILES)
    cmake_parse_arguments(EMBED "${options}" "${one}" "${multi}" ${ARGN})
    add_custom_command(
        OUTPUT ${EMBED_OUTPUT}
        COMMAND ${CMAKE_COMMAND} -DOUTPUT=${EMBED_OUTPUT} "-DFILES=${EMBED_FILES}"
                -P ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
        DEPENDS ${EMBED_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedShadersScript.cmake
        COMMENT "Embedding shaders into ${EMBED_OUTPUT}"
        VERBATIM)
    target_sources(${target} PRIVATE ${EMBED_OUTPUT})
endfunction()
