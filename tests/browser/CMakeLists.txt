# The batch report and 3D viewer in headless Chromium (see browser_test.py).
add_test(NAME browser.report_and_viewer
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.py $<TARGET_FILE:facexfer> ${FACEXFER_SHARED_DIR})
set_tests_properties(browser.report_and_viewer PROPERTIES LABELS "browser" TIMEOUT 600 SKIP_RETURN_CODE 77)
