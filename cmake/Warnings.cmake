# Warnings on for shadelab's own targets (not for the packages it uses).
add_library(shadelab_warnings INTERFACE)
target_compile_options(shadelab_warnings INTERFACE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Wnon-virtual-dtor
    -Wold-style-cast -Woverloaded-virtual -Wdouble-promotion -Wformat=2
    # -Wnull-dereference is left out: GCC 12 reports it inside std::vector::resize.
    $<$<BOOL:${SHADELAB_WERROR}>:-Werror>)

if(SHADELAB_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    add_link_options(-fsanitize=address,undefined)
endif()
