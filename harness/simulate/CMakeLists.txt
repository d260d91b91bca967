# The plant alone, open loop, driven by a valve command table (pta-harness simulate, pta.simulate).
add_library(pta_simulate open_loop.cpp)
target_link_libraries(pta_simulate PUBLIC pta_model pta_plant_file pta_harness_io)
