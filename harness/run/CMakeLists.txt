# One scenario run: its targets (in-process, processes on a bus, the rig) under one recorder loop, signals.csv, and
# its reports (junit.xml, summary.json, report.html) in the folder this process holds.
add_library(pta_run run.cpp targets.cpp recorder.cpp signals_csv.cpp run_report.cpp scenario_run.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/run_assets.cpp)
# summary.json's JSON Schema, its check kinds and units filled from their declarations (summary_schema()).
include(${PROJECT_SOURCE_DIR}/cmake/embed_text.cmake)
pta_embed_text(${CMAKE_CURRENT_BINARY_DIR}/run_assets.cpp NAMESPACE pta::harness::run_assets
               summary_schema ${CMAKE_CURRENT_SOURCE_DIR}/summary.schema.json)
add_dependencies(pta_run pta_version_header) # run_report.cpp writes the version and commit
target_link_libraries(pta_run PUBLIC pta_scenario pta_report pta_harness_io pta_model pta_controller
                      pta_controller_file pta_controller_node pta_plant_file pta_transport pta_rig pta_rig_node
                      pta_emulator_command_line pta_plant_effects spdlog::spdlog nlohmann_json::nlohmann_json)
