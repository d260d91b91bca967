# The harness in rooms, one library each with one job. A room uses only the rooms listed before it here
# (tests/cli/layout.py checks the includes against this order), so the arrows between them point one way.
set(PTA_HARNESS_ROOMS report io scenario diagnosis simulate qualify run log_replay nightly compare compensate cli)
foreach(room ${PTA_HARNESS_ROOMS})
  add_subdirectory(${room})
endforeach()

# Everything the harness is, for the Python module, the tests and the benchmarks.
add_library(pta_harness_lib INTERFACE)
target_link_libraries(pta_harness_lib INTERFACE pta_report pta_harness_io pta_scenario pta_diagnosis_files
                      pta_simulate pta_qualify pta_run pta_log_replay pta_nightly pta_compare pta_compensate)
