# shadelab_soname(VAR LIBRARY): VAR = the SONAME of the shared library file LIBRARY (e.g.
# libOSMesa.so.8), read with objdump (binutils, part of build-essential). shadelab opens some
# libraries at run time by this name instead of linking them (docs/DESIGN.md, "Start-up").
function(shadelab_soname var library)
    get_filename_component(real "${library}" REALPATH)
    execute_process(COMMAND objdump -p "${real}" OUTPUT_VARIABLE dynamic RESULT_VARIABLE failed)
    if(failed OR NOT dynamic MATCHES "SONAME +([^\n ]+)")
        message(FATAL_ERROR "shadelab: cannot read the SONAME of ${library} with objdump")
    endif()
    set(${var} "${CMAKE_MATCH_1}" PARENT_SCOPE)
endfunction()
