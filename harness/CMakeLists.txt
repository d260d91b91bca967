add_subdirectory(report)

add_library(pta_harness_lib csv.cpp open_loop.cpp scenario.cpp checks.cpp
            child_process.cpp interrupt.cpp run.cpp targets.cpp recorder.cpp signals_csv.cpp report_trace.cpp output_folder.cpp report.cpp qualify.cpp recording_file.cpp log_replay.cpp
            diagnosis_files.cpp scenario_run.cpp nightly.cpp nightly_history.cpp file_digest.cpp replay_run.cpp
            compensation_loop.cpp compare.cpp)
add_dependencies(pta_harness_lib pta_version_header) # report.cpp and compensation_loop.cpp write the version and commit
target_link_libraries(pta_harness_lib PUBLIC pta_report pta_model pta_controller pta_controller_file pta_controller_node
                      pta_plant_file pta_transport pta_rig pta_rig_node pta_emulator_command_line pta_plant_effects pta_diagnose spdlog::spdlog
                      nlohmann_json::nlohmann_json PRIVATE OpenSSL::Crypto)

add_executable(pta-harness main.cpp simulate_command.cpp map_commands.cpp run_command.cpp nightly_command.cpp
               qualify_command.cpp diagnose_command.cpp replay_command.cpp compensate_command.cpp
               compare_command.cpp)
target_link_libraries(pta-harness PRIVATE pta_harness_lib pta_plant_file pta_program)
# Where `cmake --install` puts the scenario library, seen from the installed pta-harness: the nightly's default.
include(GNUInstallDirs)
file(RELATIVE_PATH PTA_INSTALLED_SCENARIOS /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_DATADIR}/pta-harness/scenarios)
target_compile_definitions(pta-harness PRIVATE PTA_INSTALLED_SCENARIOS="${PTA_INSTALLED_SCENARIOS}")
