# The harness's side of diagnosis (the pure library is diagnose/): measured recordings read from CSV, candump, ASC and
# TRC files, and the diagnosis written as diagnosis.json, its CSV tables and its page.
add_library(pta_diagnosis_files recording_reader.cpp diagnosis_files.cpp)
target_link_libraries(pta_diagnosis_files PUBLIC pta_diagnose pta_report pta_harness_io pta_plant_file pta_plant_effects
                      pta_emulator_command_line pta_protocol)
