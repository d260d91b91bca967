# libFuzzer targets (clang, in the asan preset with PTA_FUZZ): each runs as a ctest of PTA_FUZZ_SECONDS (label fuzz;
# 20 s in ci/test, which keeps the whole under 25 minutes; -DPTA_FUZZ_SECONDS=600 for a long hunt) from its seed
# corpus in corpus/NAME and the inputs that once crashed it in regressions/NAME, which it must still get through.
# New inputs go to the build folder, never into the source tree. A crash leaves its input as fuzz-NAME-crash-* in
# the build folder: fix it and add the input to regressions/NAME.
set(PTA_FUZZ_SECONDS 20 CACHE STRING "s each libFuzzer target runs as a ctest")
function(pta_fuzz_target name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE PTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus-${name})
  file(MAKE_DIRECTORY ${work})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  if(NOT EXISTS ${regressions})
    set(regressions "")
  endif()
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name} -max_total_time=${PTA_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
                   -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/fuzz-${name}- ${work}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${regressions})
  math(EXPR timeout "${PTA_FUZZ_SECONDS} + 90")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

pta_fuzz_target(socketcand pta_protocol)
pta_fuzz_target(frames pta_rig pta_controller_node pta_controller_file pta_plant_file pta_transport)
pta_fuzz_target(candump pta_protocol)
pta_fuzz_target(recordings pta_harness_lib)
pta_fuzz_target(loaders pta_harness_lib pta_controller_file pta_plant_file)
