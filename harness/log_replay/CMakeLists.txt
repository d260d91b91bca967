# A controller build fed a recorded frame log (pta-harness replay): what it answers to the same sensor frames.
add_library(pta_log_replay log_replay.cpp replay_run.cpp)
target_link_libraries(pta_log_replay PUBLIC pta_run)
