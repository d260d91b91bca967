# The physics, pure: no I/O, no clocks, no logging.
add_library(pta_model
  maps/geometry_map.cpp maps/polynomial_map.cpp valve.cpp plant.cpp integrate.cpp maps/map_fit.cpp effects.cpp)
target_include_directories(pta_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pta_model PUBLIC Eigen3::Eigen Boost::headers)

# The plant file (YAML) around the model: the one part of model/ that reads files.
add_library(pta_plant_file file/input_file.cpp file/strict_yaml.cpp file/plant_file.cpp)
target_link_libraries(pta_plant_file PUBLIC pta_model pta_files PRIVATE PkgConfig::LIBYAML fmt::fmt)
