# The loop from a diagnosis to a controller that compensates what it found, judged on a held-out run
# (pta-harness compensate).
add_library(pta_compensate compensation_loop.cpp)
add_dependencies(pta_compensate pta_version_header)
target_link_libraries(pta_compensate PUBLIC pta_run pta_diagnosis_files)
