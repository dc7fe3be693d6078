# Installation and the Debian package: `cmake --build BUILD && (cd BUILD && cpack -G DEB)`.
# The binaries, granlabd's systemd unit, its config file with every setting documented, man
# pages generated from each program's --help, and the docs a server's admin needs. The default
# GRANLAB_NATIVE=OFF builds it for any x86-64 machine (docs/deploy.md).
include(GNUInstallDirs)
install(TARGETS granlabd granlab granlab-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES deploy/systemd/granlabd.service DESTINATION lib/systemd/system)
install(FILES deploy/debian/granlabd.json DESTINATION /etc/granlab)
install(FILES README.md docs/deploy.md docs/api.md docs/security.md docs/cli.md docs/python.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The Python client, for Debian's python3 (its dependencies are recommended, not required: a
# server needs none of them).
install(DIRECTORY client/python/granlab DESTINATION lib/python3/dist-packages
        FILES_MATCHING PATTERN "*.py" PATTERN "py.typed" PATTERN "__pycache__" EXCLUDE)

find_program(GRANLAB_HELP2MAN help2man)
if(GRANLAB_HELP2MAN)
  set(pages)
  set(granlabd_what "the granlab simulation server (JSON/HTTP API)")
  set(granlab_what "the granlab client: submit, follow and read jobs")
  set(granlab-sim_what "run one granlab scene with the engine (and the Slurm worker)")
  foreach(prog granlabd granlab granlab-sim)
    set(page ${CMAKE_BINARY_DIR}/man/${prog}.1)
    add_custom_command(OUTPUT ${page}.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${GRANLAB_HELP2MAN} --no-info --no-discard-stderr
              --version-string=${PROJECT_VERSION} "--name=${${prog}_what}" -o ${page} $<TARGET_FILE:${prog}>
      COMMAND gzip -9nf ${page}
      DEPENDS ${prog} VERBATIM)
    list(APPEND pages ${page}.gz)
  endforeach()
  add_custom_target(man_pages ALL DEPENDS ${pages})
  install(FILES ${pages} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man pages (deploy/install-deps.sh installs it)")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME granlab)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_CONTACT "granlab maintainers <granlab@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "granular-layer DEM simulations as a service: granlabd, granlab, granlab-sim")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "slurm-client, gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-requests, python3-pandas, python3-tqdm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${CMAKE_SOURCE_DIR}/deploy/debian/postinst ${CMAKE_SOURCE_DIR}/deploy/debian/prerm
    ${CMAKE_SOURCE_DIR}/deploy/debian/postrm ${CMAKE_SOURCE_DIR}/deploy/debian/conffiles)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)
