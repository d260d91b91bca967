# Google Benchmark: speed only, never asserted by a test. Figures and commands: docs/performance.md.
function(pta_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pta_model pta_plant_file pta_controller pta_harness_lib pta_test_support
                        benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE PTA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Smoke test: each benchmark runs once, briefly; the figure it prints is not checked.
  add_test(NAME bench.${name} COMMAND ${name} --benchmark_min_time=0.001)
  set_tests_properties(bench.${name} PROPERTIES LABELS "bench")
endfunction()

pta_benchmark(plant_bench plant_bench.cpp)
pta_benchmark(controller_bench controller_bench.cpp)
pta_benchmark(inproc_bench inproc_bench.cpp)

# Over a live bus with real processes; run by bench/run-bus-benchmarks, not by ctest.
add_executable(bus_round_trip bus_round_trip.cpp)
target_link_libraries(bus_round_trip PRIVATE pta_transport)
