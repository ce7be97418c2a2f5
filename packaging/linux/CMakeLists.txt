# Desktop integration and the Debian package (issue 8). `cpack -G DEB` in a build directory
# makes rotafold_<version>_<arch>.deb from these install rules; tests/packaging/ checks it.
include(GNUInstallDirs)

set(ROTAFOLD_APP_ID org.rotafold.Rotafold)  # reverse-DNS id shared by all of these files

# The desktop entry, software-centre metadata, file type and icons: only with the GUI.
if(ROTAFOLD_BUILD_GUI)
  install(FILES ${ROTAFOLD_APP_ID}.desktop DESTINATION ${CMAKE_INSTALL_DATADIR}/applications
          COMPONENT applications)
  install(FILES ${ROTAFOLD_APP_ID}.metainfo.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/metainfo
          COMPONENT applications)
  install(FILES ${ROTAFOLD_APP_ID}.mime.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages
          RENAME ${ROTAFOLD_APP_ID}.xml COMPONENT applications)
  install(FILES icons/${ROTAFOLD_APP_ID}.svg
          DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps COMPONENT applications)
  foreach(size 16 24 32 48 64 128 256 512)
    install(FILES icons/png/${size}x${size}.png
            DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/${size}x${size}/apps
            RENAME ${ROTAFOLD_APP_ID}.png COMPONENT applications)
  endforeach()
endif()

install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/examples/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/rotafold/examples COMPONENT applications
        FILES_MATCHING PATTERN "*.rfold")
# The user guide keeps its relative links: chapters, pictures and the README side by side as in
# the sources. The GUI's Help ▸ User Guide opens it from here.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/user-guide ${PROJECT_SOURCE_DIR}/docs/images
                  ${PROJECT_SOURCE_DIR}/docs/dev
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rotafold COMPONENT applications)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rotafold
        COMPONENT applications)

# Debian's own files: the machine-readable copyright and the changelog (native package:
# changelog.gz, compressed without name or time stamp so that the package is reproducible).
install(FILES ${PROJECT_SOURCE_DIR}/packaging/debian/copyright
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rotafold COMPONENT applications)
set(ROTAFOLD_CHANGELOG_GZ ${CMAKE_CURRENT_BINARY_DIR}/changelog.gz)
add_custom_command(
    OUTPUT ${ROTAFOLD_CHANGELOG_GZ}
    COMMAND gzip -9n -c ${PROJECT_SOURCE_DIR}/packaging/debian/changelog > ${ROTAFOLD_CHANGELOG_GZ}
    DEPENDS ${PROJECT_SOURCE_DIR}/packaging/debian/changelog
    COMMENT "Compressing the Debian changelog")
add_custom_target(debian_changelog ALL DEPENDS ${ROTAFOLD_CHANGELOG_GZ})
install(FILES ${ROTAFOLD_CHANGELOG_GZ} DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rotafold
        COMPONENT applications)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME rotafold)
set(CPACK_PACKAGE_VENDOR "Rotafold")
set(CPACK_PACKAGE_CONTACT "Rotafold maintainers <maintainers@rotafold.invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "folding motion of rotationally symmetric curved-crease origami")
# The extended description (the synopsis above is the Description field's first line; CPack
# indents these lines).
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION
    "Rotafold designs and inspects the folding motion of curved-crease origami
such as the origami sphere, lamp shades and bowls: analytic developable
segment shapes, key-frame motions, per-frame metrics (gaps, flatness,
ruling crossings, collisions), motion generation and exports (FOLD,
meshes, printable crease patterns, animations).
.
This package holds the desktop application rotafold and the command-line
tool rotafold-cli.")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # rotafold_<version>_<arch>.deb
# Dependencies come from the binaries' shared libraries (dpkg-shlibdeps), never from a list.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON)  # the build's debug information stays out of the package
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
