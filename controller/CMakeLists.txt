# The paper's controller as a pure library: no I/O, clocks or allocation in the step.
add_library(pta_controller trajectory.cpp feedforward.cpp valve_inversion.cpp feasibility.cpp controller.cpp)
target_link_libraries(pta_controller PUBLIC pta_model)
