# SocketCAN on a real kernel under qemu (packages from `ci/deps vcan`): a qemu that cannot start or boot fails the test.
add_test(NAME vcan.emulator_and_controller_on_socketcan
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-in-qemu ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(vcan.emulator_and_controller_on_socketcan PROPERTIES LABELS vcan TIMEOUT 900 RUN_SERIAL TRUE)
