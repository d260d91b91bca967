add_subdirectory(support)
add_subdirectory(unit)
if(PTA_INTEGRATION_TESTS)
  add_subdirectory(protocol)
  add_subdirectory(integration)
  add_subdirectory(vcan)
endif()
if(PTA_FUZZ)
  add_subdirectory(fuzz)
endif()

# Every executable also runs as a smoke test, and refuses bad input with a clear message and a non-zero exit.
set(PTA_HARNESS $<TARGET_FILE:pta-harness>)
set(EXPECT_FAILURE ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_failure)
set(PLANT ${PROJECT_SOURCE_DIR}/scenarios/plants/pta200.yaml)
add_test(NAME cli.repository_stands_alone COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/stands_alone ${PROJECT_SOURCE_DIR})
add_test(NAME cli.source_is_formatted COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/formatted ${PROJECT_SOURCE_DIR})
add_test(NAME cli.layout_points_down COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/layout.py ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.repository_stands_alone cli.source_is_formatted cli.layout_points_down PROPERTIES
                     LABELS "unit;cli")
add_test(NAME cli.simulate_step COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/simulate_step ${PTA_HARNESS} ${PROJECT_SOURCE_DIR})
add_test(NAME cli.fit_maps_reports_regions
         COMMAND sh -c "out=$($0 fit-maps $1 --region 0.02,0.03,20000,50000) && printf '%s' \"$out\" | grep -q 'z \\[0.0200, 0.0300\\] m x p_rel \\[20000, 50000\\] Pa'"
                 ${PTA_HARNESS} ${PROJECT_SOURCE_DIR}/scenarios/grids/pta200-operating.csv)
add_test(NAME cli.fit_maps_reports_once_on_a_terminal
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/fit_maps_terminal.py ${PTA_HARNESS}
                 ${PROJECT_SOURCE_DIR}/scenarios/grids/pta200-operating.csv)
add_test(NAME cli.simulate_refuses_bad_valve_csv
         COMMAND ${EXPECT_FAILURE} "bad-valve.csv:3: column 'v': 'x' is not a finite number"
                 ${PTA_HARNESS} simulate ${PLANT} --valve ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad-valve.csv)
add_test(NAME cli.simulate_refuses_valve_outside_range
         COMMAND ${EXPECT_FAILURE} "valve-out-of-range.csv: valve profile: v must lie in \\[-1, 1\\] \\(row 2\\)"
                 ${PTA_HARNESS} simulate ${PLANT} --valve ${CMAKE_CURRENT_SOURCE_DIR}/cli/valve-out-of-range.csv)
add_test(NAME cli.simulate_refuses_bad_plant
         COMMAND ${EXPECT_FAILURE} "bad-plant.yaml: load.mass: must lie in"
                 ${PTA_HARNESS} simulate ${CMAKE_CURRENT_SOURCE_DIR}/cli/bad-plant.yaml
                 --valve ${PROJECT_SOURCE_DIR}/scenarios/valve/step.csv)
# Values without physical sense (issue 15: each ran and exited 0).
add_test(NAME cli.simulate_refuses_a_mass_beyond_physical_sense
         COMMAND ${EXPECT_FAILURE} "heavy-plant.yaml: load.mass: must lie in \\[0.001, 100000\\] \\(got 1e\\+308\\)"
                 ${PTA_HARNESS} simulate ${CMAKE_CURRENT_SOURCE_DIR}/cli/heavy-plant.yaml
                 --valve ${PROJECT_SOURCE_DIR}/scenarios/valve/step.csv)
add_test(NAME cli.simulate_refuses_an_initial_pressure_below_vacuum
         COMMAND ${EXPECT_FAILURE} "--initial-pressure -200000 Pa: must lie in \\(-101325, 148675\\] Pa"
                 ${PTA_HARNESS} simulate ${PLANT} --valve ${PROJECT_SOURCE_DIR}/scenarios/valve/step.csv
                 --initial-pressure -2e5)
add_test(NAME cli.simulate_refuses_a_duration_beyond_memory
         COMMAND ${EXPECT_FAILURE} "--duration 1e\\+308 s at --period 0.001 s: more than 10000000 samples"
                 ${PTA_HARNESS} simulate ${PLANT} --valve ${PROJECT_SOURCE_DIR}/scenarios/valve/step.csv
                 --duration 1e308)
add_test(NAME cli.simulate_refuses_a_valve_profile_beyond_memory
         COMMAND ${EXPECT_FAILURE} "valve-far-future.csv: the profile ends at t = 1000000000 s, more than 10000000 samples"
                 ${PTA_HARNESS} simulate ${PLANT} --valve ${CMAKE_CURRENT_SOURCE_DIR}/cli/valve-far-future.csv)
add_test(NAME cli.fit_maps_refuses_a_value_beyond_physical_sense
         COMMAND ${EXPECT_FAILURE} "huge-grid-value.csv: data row 1: F = 1e\\+300 N lies outside"
                 ${PTA_HARNESS} fit-maps ${CMAKE_CURRENT_SOURCE_DIR}/cli/huge-grid-value.csv)
# Inputs that are not files (issue 15: /dev/zero read until memory ran out, a FIFO hung).
add_test(NAME cli.simulate_refuses_a_device_as_plant
         COMMAND ${EXPECT_FAILURE} "/dev/zero: is not a regular file"
                 ${PTA_HARNESS} simulate /dev/zero --valve ${PROJECT_SOURCE_DIR}/scenarios/valve/step.csv)
add_test(NAME cli.simulate_refuses_a_fifo_as_valve_profile
         COMMAND sh -c "rm -f \"$2\" && mkfifo \"$2\" && exec \"$0\" \"is a FIFO, not a file\" \"$1\" simulate \"$3\" --valve \"$2\""
                 ${EXPECT_FAILURE} ${PTA_HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/valve.fifo ${PLANT})
add_test(NAME cli.run_refuses_a_fifo_as_scenario
         COMMAND sh -c "rm -f \"$2\" && mkfifo \"$2\" && exec \"$0\" \"is a FIFO, not a file\" \"$1\" run \"$2\" --out \"$2.out\""
                 ${EXPECT_FAILURE} ${PTA_HARNESS} ${CMAKE_CURRENT_BINARY_DIR}/scenario.fifo)
add_test(NAME cli.fit_maps_refuses_ragged_grid
         COMMAND ${EXPECT_FAILURE} "ragged-grid.csv:3: 3 cells where the header has 4"
                 ${PTA_HARNESS} fit-maps ${CMAKE_CURRENT_SOURCE_DIR}/cli/ragged-grid.csv)
add_test(NAME cli.emulator_refuses_a_bad_served_bus_address
         COMMAND ${EXPECT_FAILURE} "--serve-bus 127.0.0.1:http: expected ADDRESS:PORT, PORT in 0..65535"
                 $<TARGET_FILE:pta-emulator> ${PROJECT_SOURCE_DIR}/scenarios/plants/pta200.yaml
                 --serve-bus 127.0.0.1:http)
add_test(NAME cli.emulator_refuses_options_out_of_range
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/emulator_option_ranges $<TARGET_FILE:pta-emulator> ${PTA_HARNESS}
                 ${PLANT})
set_tests_properties(cli.emulator_refuses_options_out_of_range PROPERTIES LABELS "unit;cli" TIMEOUT 60)
# A host name serves (it was "Invalid argument"); a port in use is refused naming it.
add_test(NAME cli.emulator_serves_a_bus_on_a_host_name
         COMMAND $<TARGET_FILE:pta-emulator> ${PLANT} --serve-bus localhost:0 --duration 0.05)
add_test(NAME cli.bus_refuses_a_port_in_use
         COMMAND sh -c "\"$0\" --port 0 --port-file \"$2\" & bus=$!; sleep 0.5; \"$1\" \"cannot listen: Address already in use\" \"$0\" --port \"$(cat \"$2\")\"; status=$?; kill $bus; exit $status"
                 $<TARGET_FILE:pta-bus> ${EXPECT_FAILURE} ${CMAKE_CURRENT_BINARY_DIR}/port-in-use.port)
add_test(NAME cli.nightly_refuses_a_folder_without_scenarios
         COMMAND sh -c "mkdir -p \"$3\" && exec \"$0\" \"$1\" \"$2\" nightly --scenarios \"$3\" --out \"$3/out\""
                 ${EXPECT_FAILURE} "no scenario files \\(\\*\\.yaml\\) to run" ${PTA_HARNESS}
                 ${CMAKE_CURRENT_BINARY_DIR}/empty-scenarios)
set_tests_properties(cli.simulate_step cli.fit_maps_reports_regions cli.fit_maps_reports_once_on_a_terminal
                     cli.simulate_refuses_bad_valve_csv
                     cli.simulate_refuses_valve_outside_range cli.simulate_refuses_bad_plant
                     cli.fit_maps_refuses_ragged_grid cli.emulator_refuses_a_bad_served_bus_address
                     cli.nightly_refuses_a_folder_without_scenarios cli.emulator_serves_a_bus_on_a_host_name
                     cli.bus_refuses_a_port_in_use cli.simulate_refuses_a_mass_beyond_physical_sense
                     cli.simulate_refuses_an_initial_pressure_below_vacuum cli.simulate_refuses_a_duration_beyond_memory
                     cli.simulate_refuses_a_valve_profile_beyond_memory
                     cli.fit_maps_refuses_a_value_beyond_physical_sense cli.simulate_refuses_a_device_as_plant
                     cli.simulate_refuses_a_fifo_as_valve_profile cli.run_refuses_a_fifo_as_scenario
                     PROPERTIES LABELS "unit;cli" TIMEOUT 20)

# A bad scenario stops before anything starts, naming the file, the field and the rule; a rig needs --rig and never
# takes faults or hidden effects.
set(CLI_SCENARIOS ${CMAKE_CURRENT_SOURCE_DIR}/cli/scenarios)
add_test(NAME cli.buses_warn_beyond_loopback
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/warns_beyond_loopback $<TARGET_FILE:pta-bus>
                 $<TARGET_FILE:pta-emulator> ${PLANT})
set_tests_properties(cli.buses_warn_beyond_loopback PROPERTIES LABELS "unit;cli")
# Values the wire cannot carry or that make no physical sense: refused with file, field and range (one case each).
add_test(NAME cli.run_refuses_values_out_of_range
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/range_discipline.py ${PTA_HARNESS}
                 ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/cli-range)
set_tests_properties(cli.run_refuses_values_out_of_range PROPERTIES LABELS "unit;cli")
# Units in every CSV header the harness writes, and its readers taking them (docs/conventions.md, "CSV columns").
add_test(NAME cli.csv_headers_name_units
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/csv_units.py ${PTA_HARNESS} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/cli-csv-units)
set_tests_properties(cli.csv_headers_name_units PROPERTIES LABELS "cli")
add_test(NAME cli.run_refuses_overlapping_moves
         COMMAND ${EXPECT_FAILURE} "overlapping-moves.yaml: moves\\[1\\].at: starts before the previous move ends"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/overlapping-moves.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-1)
add_test(NAME cli.run_refuses_cut_breakaways_without_compensation
         COMMAND ${EXPECT_FAILURE} "cut-breakaways-without-compensation.yaml: cut_breakaways: is for pta-harness compensate's diagnosis: it needs a compensation field"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/cut-breakaways-without-compensation.yaml
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-9)
add_test(NAME cli.run_refuses_a_rig_without_the_rig_flag
         COMMAND ${EXPECT_FAILURE} "rig.yaml: target is a rig: run with --rig"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/rig.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-2)
add_test(NAME cli.run_refuses_effects_on_a_rig
         COMMAND ${EXPECT_FAILURE} "rig-with-effects.yaml: target: faults and hidden effects are for the emulator only"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/rig-with-effects.yaml --rig --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-3)
add_test(NAME cli.run_refuses_another_bus_for_a_rig
         COMMAND ${EXPECT_FAILURE} "rig.yaml: a rig brings its own bus"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/rig.yaml --rig --bus socketcan:vcan0
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-4)
add_test(NAME cli.run_refuses_a_sweep_that_does_not_shrink
         COMMAND ${EXPECT_FAILURE} "sweep-growing.yaml: sweep.durations: must lie in \\[0.001, 600\\] s and shrink strictly \\(item 2\\)"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/sweep-growing.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-5)
add_test(NAME cli.run_refuses_a_whole_run_check_as_sweep_probe
         COMMAND ${EXPECT_FAILURE} "sweep-whole-run-probe.yaml: sweep.each_move\\[0\\].check: a sweep's each_move checks look at one move"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/sweep-whole-run-probe.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-6)
add_test(NAME cli.qualify_refuses_a_move_beyond_the_travel_limit
         COMMAND ${EXPECT_FAILURE} "qualify-beyond-travel.yaml: geometries\\[0\\].length: the move's target lies beyond"
                 ${PTA_HARNESS} qualify ${CLI_SCENARIOS}/qualify-beyond-travel.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-q)
add_test(NAME cli.run_refuses_a_controller_period_the_rig_does_not_have
         COMMAND ${EXPECT_FAILURE} "controller-2ms.yaml: control_period 0.002 s differs from the rig's sensor period 0.001 s"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/period-mismatch.yaml --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-7)
add_test(NAME cli.run_without_faults_refuses_a_scenario_without_faults
         COMMAND ${EXPECT_FAILURE} "period-mismatch.yaml: --without-faults: the scenario has no fault or hidden effect"
                 ${PTA_HARNESS} run ${CLI_SCENARIOS}/period-mismatch.yaml --without-faults
                 --out ${CMAKE_CURRENT_BINARY_DIR}/cli-run-8)
set_tests_properties(cli.run_refuses_overlapping_moves cli.run_refuses_cut_breakaways_without_compensation
                     cli.run_refuses_a_rig_without_the_rig_flag
                     cli.run_refuses_effects_on_a_rig cli.run_refuses_another_bus_for_a_rig
                     cli.run_refuses_a_sweep_that_does_not_shrink cli.run_refuses_a_whole_run_check_as_sweep_probe
                     cli.qualify_refuses_a_move_beyond_the_travel_limit
                     cli.run_refuses_a_controller_period_the_rig_does_not_have
                     cli.run_without_faults_refuses_a_scenario_without_faults PROPERTIES LABELS "unit;cli")

# --version, exit codes, log levels and bash completion on every program (docs/conventions.md).
add_test(NAME cli.conventions COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/conventions ${PROJECT_BINARY_DIR}/bin
                                      ${PROJECT_SOURCE_DIR})
add_test(NAME cli.installed COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli/installed ${PROJECT_BINARY_DIR})
