# Installation and the Debian package. Layout (FHS, under CMAKE_INSTALL_PREFIX):
#   bin/jointwear, bin/jointwear-cli
#   share/jointwear/studies/*.json, share/jointwear/sweeps/*.json
#   share/applications/jointwear.desktop, share/mime/packages/jointwear.xml
#   share/icons/hicolor/scalable/apps/jointwear.svg
# The build tree gets the same share/jointwear/ beside its bin/, so the CLI
# finds its studies the same way in both (app/cli/study_locator.cpp).
include(GNUInstallDirs)

set(JW_SHARE_SUBDIR ${CMAKE_INSTALL_DATADIR}/jointwear)
add_custom_target(jw_share_tree ALL
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/resources/studies
          ${CMAKE_BINARY_DIR}/${JW_SHARE_SUBDIR}/studies
  COMMAND ${CMAKE_COMMAND} -E copy_directory ${PROJECT_SOURCE_DIR}/resources/sweeps
          ${CMAKE_BINARY_DIR}/${JW_SHARE_SUBDIR}/sweeps
  COMMENT "Copying the bundled studies and sweeps into the build tree's ${JW_SHARE_SUBDIR}")
add_dependencies(jointwear-cli jw_share_tree)

install(TARGETS jointwear-cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET jointwear)
  install(TARGETS jointwear RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/studies ${PROJECT_SOURCE_DIR}/resources/sweeps
        DESTINATION ${JW_SHARE_SUBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/resources/desktop/jointwear.desktop
        DESTINATION ${CMAKE_INSTALL_DATADIR}/applications)
install(FILES ${PROJECT_SOURCE_DIR}/resources/desktop/jointwear-mime.xml
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mime/packages RENAME jointwear.xml)
install(FILES ${PROJECT_SOURCE_DIR}/resources/icons/jointwear.svg
        DESTINATION ${CMAKE_INSTALL_DATADIR}/icons/hicolor/scalable/apps)

# cpack -G DEB (in the build folder) makes jointwear_<version>_<arch>.deb. Its
# dependencies are Debian's runtime packages, found by dpkg-shlibdeps from the
# linked libraries, plus the plugins Qt loads at run time (SQLite driver, xcb).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME jointwear)
set(CPACK_PACKAGE_VENDOR "JointWear")
set(CPACK_PACKAGE_CONTACT "JointWear developers <jointwear@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Clearance spherical joint dynamics and wear workbench")
set(CPACK_PACKAGE_INSTALL_DIRECTORY jointwear)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libqt6sql6-sqlite")
if(TARGET jointwear)
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", qt6-qpa-plugins, libgl1-mesa-dri")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "openmpi-bin")
include(CPack)
