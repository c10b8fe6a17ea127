# Every kind of .glb facexfer writes, through the Khronos glTF validator (see validator_test.py).
add_test(NAME glb.khronos_validator
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/validator_test.py $<TARGET_FILE:facexfer> ${FACEXFER_SHARED_DIR})
set_tests_properties(glb.khronos_validator PROPERTIES LABELS "validator" TIMEOUT 600 SKIP_RETURN_CODE 77)
