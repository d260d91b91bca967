# New chamber geometries qualified on a rig (pta-harness qualify): what the controller can reach with each, read from
# a qualification file and written as qualification.csv, envelope.csv and report.html.
add_library(pta_qualify qualify.cpp qualify_file.cpp)
target_link_libraries(pta_qualify PUBLIC pta_model pta_controller pta_plant_file pta_report PRIVATE pta_files fmt::fmt)
