add_library(pta_harness_lib csv.cpp open_loop.cpp closed_loop.cpp reference_moves.cpp)
target_link_libraries(pta_harness_lib PUBLIC pta_model pta_controller)

add_executable(pta-harness main.cpp simulate_command.cpp map_commands.cpp)
target_link_libraries(pta-harness PRIVATE pta_harness_lib pta_plant_file CLI11::CLI11 spdlog::spdlog)
