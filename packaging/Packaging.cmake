# CPack: a Debian package with both executables, a .desktop entry and an icon. The dependencies
# are computed from the binaries (dpkg-shlibdeps), so the package installs on a clean Debian 12.
install(FILES ${PROJECT_SOURCE_DIR}/packaging/sorter.desktop DESTINATION share/applications)
install(FILES ${PROJECT_SOURCE_DIR}/packaging/sorter.svg
        DESTINATION share/icons/hicolor/scalable/apps)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/ DESTINATION share/sorter)

# `cpack` installs the two programs and the files only: it need not build the tests first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)

set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "sorter")
set(CPACK_PACKAGE_VENDOR "Sorter team")
set(CPACK_PACKAGE_CONTACT "Sorter team <sorter@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_INSTALL_DIRECTORY "sorter")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_STRIP_FILES ON) # the debug information stays in the build tree
# Qt loads these at run time (the platform plugin, SQLite, fonts, Chinese fonts and Qt's own
# translations for the zh_CN window); dpkg-shlibdeps cannot see them.
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "qt6-qpa-plugins, libqt6sql6-sqlite, fonts-dejavu-core, fonts-noto-cjk, qt6-translations-l10n")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
