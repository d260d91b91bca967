# What a scenario is and how it is judged: the scenario file's reader, the trace rows a run yields, the check kinds
# (one row each in check_kinds.hpp) and the checks that judge the rows as they come, and the trace a report plots.
add_library(pta_scenario scenario.cpp checks.cpp report_trace.cpp)
target_link_libraries(pta_scenario PUBLIC pta_report pta_harness_io pta_model pta_plant_file pta_plant_effects pta_rig
                      pta_transport nlohmann_json::nlohmann_json)
