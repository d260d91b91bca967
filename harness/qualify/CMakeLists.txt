# A new chamber geometry qualified against a load: what the controller can reach with it (pta-harness qualify).
add_library(pta_qualify qualify.cpp)
target_link_libraries(pta_qualify PUBLIC pta_model pta_controller)
