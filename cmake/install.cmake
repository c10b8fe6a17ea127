# Installation: `cmake --install build --prefix P` puts bin/facexfer, the libraries, the headers
# (P/include/facexfer/<module>/...) and lib/cmake/facexfer/ (facexferConfig.cmake with the targets
# facexfer::core, ::render, ::detect, ::fit, ::pipeline) under P. `cpack -G DEB` in the
# build folder makes a Debian package of the same.
include(CMakePackageConfigHelpers)

install(TARGETS facexfer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Public headers, in the layout the sources include them by ("core/mesh.h", "fit/fit_template.h").
# Headers that expose a heavy third-party type are internal and stay out.
install(DIRECTORY src/core src/pipeline DESTINATION ${FACEXFER_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(DIRECTORY render detect fit DESTINATION ${FACEXFER_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h"
        PATTERN "drawing.h" EXCLUDE PATTERN "face_geometry.h" EXCLUDE)
install(FILES "${FACEXFER_GENERATED_INCLUDE}/core/config.h" DESTINATION ${FACEXFER_INSTALL_INCLUDEDIR}/core)

set(FACEXFER_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/facexfer)
install(EXPORT facexferTargets NAMESPACE facexfer:: DESTINATION ${FACEXFER_CMAKE_DIR})
configure_package_config_file(cmake/facexferConfig.cmake.in "${PROJECT_BINARY_DIR}/facexferConfig.cmake"
                              INSTALL_DESTINATION ${FACEXFER_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/facexferConfigVersion.cmake" COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/facexferConfig.cmake" "${PROJECT_BINARY_DIR}/facexferConfigVersion.cmake"
        DESTINATION ${FACEXFER_CMAKE_DIR})
install(FILES README.md LICENSE CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# Debian package: the binary, the library and its headers; runtime libraries found by
# dpkg-shlibdeps, data files the tool reads at run time as dependencies.
set(CPACK_PACKAGE_NAME facexfer)
set(CPACK_PACKAGE_VENDOR "facexfer authors")
set(CPACK_PACKAGE_CONTACT "facexfer authors <facexfer@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_RESOURCE_FILE_LICENSE "${PROJECT_SOURCE_DIR}/LICENSE")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libdlib-data, opencv-data")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libjs-three")
set(CPACK_GENERATOR DEB)
include(CPack)
