# Unit tests: GoogleTest, one executable per area, each test named after the property it checks.
function(pta_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pta_model pta_plant_file pta_controller pta_controller_file pta_harness_lib
                        pta_protocol pta_dbc pta_rig pta_transport pta_emulator_command_line pta_test_support
                        GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

include(GoogleTest)
pta_unit_test(controller_test controller_test.cpp controller_file_test.cpp compensation_test.cpp)
pta_unit_test(model_test maps/map_partials_test.cpp maps/geometry_map_test.cpp valve_test.cpp plant_test.cpp
              maps/map_fit_test.cpp plant_file_test.cpp strict_yaml_test.cpp reference_rig_test.cpp)
pta_unit_test(protocol_test protocol_test.cpp)
pta_unit_test(emulator_test emulator_test.cpp)
pta_unit_test(harness_test harness/qualify_test.cpp harness/checks_test.cpp harness/rig_description_test.cpp
              harness/report_test.cpp harness/recorder_test.cpp harness/report_trace_test.cpp
              harness/output_folder_test.cpp harness/csv_test.cpp harness/compare_test.cpp)
pta_unit_test(diagnose_test diagnose_test.cpp)
