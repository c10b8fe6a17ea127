# The installed package used by another project, and the Debian package (see install_test.sh).
add_test(NAME install.consumer_and_deb
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${FACEXFER_SHARED_DIR})
set_tests_properties(install.consumer_and_deb PROPERTIES LABELS "install" TIMEOUT 900 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
