# pta-harness: main and its thin commands, each over the room that does the work.
add_executable(pta-harness main.cpp simulate_command.cpp map_commands.cpp run_command.cpp nightly_command.cpp
               qualify_command.cpp diagnose_command.cpp replay_command.cpp compensate_command.cpp
               compare_command.cpp schema_command.cpp)
target_link_libraries(pta-harness PRIVATE pta_harness_lib pta_plant_file pta_program)
# Where `cmake --install` puts the scenario library, seen from the installed pta-harness: the nightly's default.
include(GNUInstallDirs)
file(RELATIVE_PATH PTA_INSTALLED_SCENARIOS /prefix/${CMAKE_INSTALL_BINDIR} /prefix/${CMAKE_INSTALL_DATADIR}/pta-harness/scenarios)
target_compile_definitions(pta-harness PRIVATE PTA_INSTALLED_SCENARIOS="${PTA_INSTALLED_SCENARIOS}")
