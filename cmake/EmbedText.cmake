# Builds text files (the suite report's style and script) into the binary: each file becomes a
# function returning its text, `std::string_view NAME()`, in a generated C++ source. Editing a
# file re-runs the generation.
#   shadelab_embed_text(TARGET OUTPUT file.cpp HEADER "suite/report_page.h" NAMESPACE ns
#                       FILES a.css b.js NAMES cssFunction jsFunction)
function(shadelab_embed_text target)
    cmake_parse_arguments(EMBED "" "OUTPUT;HEADER;NAMESPACE" "FILES;NAMES" ${ARGN})
    add_custom_command(
        OUTPUT ${EMBED_OUTPUT}
        COMMAND ${CMAKE_COMMAND} -DOUTPUT=${EMBED_OUTPUT} "-DFILES=${EMBED_FILES}"
                "-DNAMES=${EMBED_NAMES}" -DHEADER=${EMBED_HEADER} -DNAMESPACE=${EMBED_NAMESPACE}
                -P ${PROJECT_SOURCE_DIR}/cmake/EmbedTextScript.cmake
        DEPENDS ${EMBED_FILES} ${PROJECT_SOURCE_DIR}/cmake/EmbedTextScript.cmake
        COMMENT "Embedding ${EMBED_NAMES} into ${EMBED_OUTPUT}"
        VERBATIM)
    target_sources(${target} PRIVATE ${EMBED_OUTPUT})
endfunction()
