# The paper's controller as a pure library: no I/O, clocks or allocation in the step.
add_library(pta_controller trajectory.cpp feedforward.cpp valve_inversion.cpp feasibility.cpp controller.cpp)
target_link_libraries(pta_controller PUBLIC pta_model)

# The controller file (YAML) around the library.
add_library(pta_controller_file file/controller_file.cpp)
# It reads the effects it compensates from the model's plant file by the emulator's names for them (one vocabulary).
target_link_libraries(pta_controller_file PUBLIC pta_controller pta_plant_file PRIVATE pta_plant_effects)

# The controller as a node on the bus (wire protocol), for pta-controller and the harness's inproc target.
add_library(pta_controller_node node.cpp)
target_link_libraries(pta_controller_node PUBLIC pta_controller pta_protocol PRIVATE spdlog::spdlog)

# pta-controller, the build under test: a thin process around the node.
add_executable(pta-controller main.cpp)
target_link_libraries(pta-controller PRIVATE pta_controller_node pta_controller_file pta_transport pta_program
                      spdlog::spdlog)
