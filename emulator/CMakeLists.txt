# The rig's nodes around the plant (pure), and pta-emulator, the process that puts them on a bus.
add_library(pta_rig rig.cpp)
target_link_libraries(pta_rig PUBLIC pta_model pta_protocol)

add_executable(pta-emulator main.cpp)
target_link_libraries(pta-emulator PRIVATE pta_rig pta_plant_file pta_transport CLI11::CLI11 spdlog::spdlog)
