# cmake --install: Debian's layout (GNUInstallDirs) under any prefix, DESTDIR honoured.
#
#   bin/shadelab                                  the program
#   lib/shadelab/libshadelab-oiio.so              its image module, opened on demand (RUNPATH
#                                                 $ORIGIN/../lib/shadelab, so the tree can move)
#   lib/shadelab/libshadelab-cairo.so             its chart module (bench), the same way
#   share/man/man1/shadelab.1.gz, shadelab-COMMAND.1.gz   help2man, from each command's --help
#   share/bash-completion/completions/shadelab    `shadelab completion bash`
#   share/zsh/vendor-completions/_shadelab        `shadelab completion zsh` (site-functions
#                                                 outside /usr, which is in zsh's fpath there)
#   share/doc/shadelab/                           README.md, docs/, copyright (LICENSE)
#   share/shadelab/assets/                        the models of assets/, to try the commands on
#
# The module goes to lib/shadelab, not lib/<triplet>/shadelab: GNUInstallDirs picks the
# triplet only for the prefix /usr at configure time, while the .deb installs a /usr/local
# build tree under /usr (cmake/Package.cmake). Debian keeps such private modules in /usr/lib/PACKAGE.
include(GNUInstallDirs)

set(SHADELAB_MODULE_INSTALL_DIR lib/shadelab)
file(RELATIVE_PATH module_from_bin /${CMAKE_INSTALL_BINDIR} /${SHADELAB_MODULE_INSTALL_DIR})
set_target_properties(shadelab PROPERTIES INSTALL_RPATH "$ORIGIN/${module_from_bin}")
install(TARGETS shadelab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS shadelab_oiio shadelab_cairo LIBRARY DESTINATION ${SHADELAB_MODULE_INSTALL_DIR})

# Man pages and completion scripts, written by the built binary (so they say what it does).
option(SHADELAB_MAN_PAGES "Write man pages with help2man and install them" ON)
set(shell_files_dir ${PROJECT_BINARY_DIR}/share)
set(completion_outputs ${shell_files_dir}/completions/shadelab ${shell_files_dir}/completions/_shadelab)
add_custom_command(OUTPUT ${completion_outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${shell_files_dir}/completions
    COMMAND ${CMAKE_COMMAND} -DSHADELAB=$<TARGET_FILE:shadelab> -DOUTPUT_DIR=${shell_files_dir}/completions
            -P ${PROJECT_SOURCE_DIR}/cmake/Completions.cmake
    DEPENDS shadelab ${PROJECT_SOURCE_DIR}/cmake/Completions.cmake
    COMMENT "Writing the bash and zsh completion scripts"
    VERBATIM)
set(shell_files ${completion_outputs})
if(SHADELAB_MAN_PAGES)
    find_program(SHADELAB_HELP2MAN help2man REQUIRED)
    set(man_stamp ${shell_files_dir}/man1.stamp)
    add_custom_command(OUTPUT ${man_stamp}
        COMMAND ${CMAKE_COMMAND} -DSHADELAB=$<TARGET_FILE:shadelab> -DHELP2MAN=${SHADELAB_HELP2MAN}
                -DVERSION=${PROJECT_VERSION} -DOUTPUT_DIR=${shell_files_dir}/man1
                -P ${PROJECT_SOURCE_DIR}/cmake/ManPages.cmake
        COMMAND ${CMAKE_COMMAND} -E touch ${man_stamp}
        DEPENDS shadelab ${PROJECT_SOURCE_DIR}/cmake/ManPages.cmake
        COMMENT "Writing the man pages (help2man)"
        VERBATIM)
    list(APPEND shell_files ${man_stamp})
    install(DIRECTORY ${shell_files_dir}/man1 DESTINATION ${CMAKE_INSTALL_MANDIR})
endif()
add_custom_target(shadelab_shell_files ALL DEPENDS ${shell_files})

install(FILES ${shell_files_dir}/completions/shadelab DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions)
# zsh reads /usr/share/zsh/vendor-completions (packages) and /usr/local/share/zsh/site-functions
# (local installs): the prefix decides at install time, when cpack's own prefix is known.
install(CODE "
    if(CMAKE_INSTALL_PREFIX MATCHES \"(^|/)usr/?$\")
        set(zsh_completions \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/zsh/vendor-completions\")
    else()
        set(zsh_completions \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/zsh/site-functions\")
    endif()
    file(INSTALL DESTINATION \"\${zsh_completions}\" TYPE FILE FILES \"${shell_files_dir}/completions/_shadelab\")
")

install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME copyright)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shadelab/assets)
