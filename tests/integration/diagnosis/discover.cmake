# Run by ctest as it starts (TEST_INCLUDE_FILES, as gtest_discover_tests does): one diagnosis.finds_NAME test for
# each candidate that its declaration gives test magnitudes (emulator/conditions.hpp), listed by the built
# pta-test-candidates. Set by tests/integration/CMakeLists.txt: CANDIDATES, PYTHON, SCRIPT, OUT, ENVIRONMENT.
execute_process(COMMAND "${CANDIDATES}" --names OUTPUT_VARIABLE names RESULT_VARIABLE listed ERROR_VARIABLE why)
if(NOT listed EQUAL 0)
  # The list cannot be made (not built?): a test that fails saying so, never fewer tests in silence.
  add_test(diagnosis.candidates_are_listed "${CANDIDATES}" --names)
  set_tests_properties(diagnosis.candidates_are_listed PROPERTIES LABELS "integration;diagnosis")
  return()
endif()
string(REGEX REPLACE "\n$" "" names "${names}")
string(REPLACE "\n" ";" names "${names}")
foreach(effect IN LISTS names)
  add_test(diagnosis.finds_${effect} "${PYTHON}" "${SCRIPT}" effect ${effect} "${OUT}/diagnosis-finds_${effect}")
  set_tests_properties(diagnosis.finds_${effect} PROPERTIES LABELS "integration;diagnosis" TIMEOUT 600
                       ENVIRONMENT "${ENVIRONMENT}")
endforeach()
