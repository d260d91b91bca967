# What the tests and benchmarks share and no program uses: the closed loop in one thread (the plant integrated, the
# controller stepped) and the paper's Fig. 7 moves with their feedforward valve profile.
add_library(pta_test_support closed_loop.cpp reference_moves.cpp)
target_include_directories(pta_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(pta_test_support PUBLIC pta_model pta_controller pta_harness_lib)

# The candidates that tests hide alone, from their declarations: ctest makes diagnosis.finds_NAME of each
# (tests/integration/diagnosis/discover.cmake), and diagnosis.py draws their magnitudes.
add_executable(pta-test-candidates candidate_list.cpp)
target_link_libraries(pta-test-candidates PRIVATE pta_rig)
