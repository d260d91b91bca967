# The rig's nodes around the plant (pure), and pta-emulator, the process that puts them on a bus.
add_library(pta_rig conditions.cpp rig.cpp)
target_link_libraries(pta_rig PUBLIC pta_model pta_protocol)
# The rig as a node on a bus: pta-emulator's loops and the harness's inproc target.
add_library(pta_rig_node node.cpp)
target_link_libraries(pta_rig_node PUBLIC pta_rig pta_transport)

# Effects by name from YAML: a scenario's emulator.effects, a plant file's effects section.
add_library(pta_plant_effects plant_effects.cpp)
target_link_libraries(pta_plant_effects PUBLIC pta_rig pta_plant_file)

# pta-emulator's options: its parser, and the arguments the harness starts it with.
add_library(pta_emulator_command_line command_line.cpp)
target_link_libraries(pta_emulator_command_line PUBLIC pta_rig pta_plant_effects pta_transport pta_program CLI11::CLI11)

add_executable(pta-emulator main.cpp)
target_link_libraries(pta-emulator PRIVATE pta_emulator_command_line pta_rig_node pta_plant_file pta_program
                      nlohmann_json::nlohmann_json)
