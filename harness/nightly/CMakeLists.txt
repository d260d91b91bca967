# A folder of scenarios run as child processes, merged into one report, and the history of earlier nights.
add_library(pta_nightly nightly.cpp nightly_history.cpp)
target_link_libraries(pta_nightly PUBLIC pta_run)
