# Diagnosis of measured data, pure: replay of a recording on the model, residuals, fits of the candidate effects.
# Over model/ (the physics) and the rig's one table of effect names and fields (emulator/rig).
add_library(pta_diagnose recording.cpp shooting.cpp candidates.cpp diagnose.cpp evidence.cpp)
target_link_libraries(pta_diagnose PUBLIC pta_model pta_rig)
