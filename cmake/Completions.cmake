# cmake -DSHADELAB=BIN -DOUTPUT_DIR=DIR -P Completions.cmake: DIR/shadelab (bash) and
# DIR/_shadelab (zsh), as `shadelab completion bash|zsh` prints them.
foreach(shell_file "bash;shadelab" "zsh;_shadelab")
    list(GET shell_file 0 shell)
    list(GET shell_file 1 name)
    execute_process(COMMAND ${SHADELAB} completion ${shell} OUTPUT_FILE ${OUTPUT_DIR}/${name}.new
                    RESULT_VARIABLE status)
    if(NOT status EQUAL 0)
        message(FATAL_ERROR "Completions.cmake: ${SHADELAB} completion ${shell} failed (${status})")
    endif()
    file(RENAME ${OUTPUT_DIR}/${name}.new ${OUTPUT_DIR}/${name})
endforeach()
