# CPack: a Debian package with both executables (the .desktop entry and icon come with the GUI).
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGE_NAME "sorter")
set(CPACK_PACKAGE_VENDOR "Sorter team")
set(CPACK_PACKAGE_CONTACT "Sorter team <sorter@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
include(CPack)
