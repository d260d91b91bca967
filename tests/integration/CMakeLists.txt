# Real processes on a real TCP bus, watched and driven by Debian's python3-can (installed by `ci/deps integration`).
# The rate-sensitive ones run alone so that a parallel build job cannot starve the 1 kHz loop.
function(pta_integration_test name)
  add_test(NAME integration.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${name}.py ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 120 ${ARGN}
                       ENVIRONMENT "PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
endfunction()

pta_integration_test(python_can_client RUN_SERIAL TRUE)
pta_integration_test(controller_tracks_over_bus RUN_SERIAL TRUE)
pta_integration_test(malformed_input RUN_SERIAL TRUE)
pta_integration_test(lockstep_determinism)
