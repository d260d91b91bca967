# Real processes on a real TCP bus, watched and driven by Debian's python3-can (installed by `ci/deps integration`).
# The rate-sensitive ones run alone so that a parallel build job cannot starve the 1 kHz loop. The scripts sit by
# subject (bus/, diagnosis/, commands/) and import the helpers at the top (rig_processes, pta_wire, browser, case_list).
function(pta_integration_test script)
  get_filename_component(name ${script} NAME)
  add_test(NAME integration.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script}.py ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration TIMEOUT 120 ${ARGN}
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
endfunction()

pta_integration_test(bus/python_can_client RUN_SERIAL TRUE)
pta_integration_test(bus/controller_tracks_over_bus RUN_SERIAL TRUE)
pta_integration_test(malformed_input RUN_SERIAL TRUE)
pta_integration_test(bus/lockstep_determinism)
pta_integration_test(diagnosis/log_formats TIMEOUT 300)
pta_integration_test(bus/served_bus)
pta_integration_test(bus/served_bus_under_load RUN_SERIAL TRUE)
pta_integration_test(inproc_matches_processes TIMEOUT 600)
pta_integration_test(commands/nightly_shards)
pta_integration_test(commands/ci_examples TIMEOUT 300)
pta_integration_test(commands/nightly_history)
pta_integration_test(commands/qualify_report)
pta_integration_test(bus/bus_never_reading_client)
pta_integration_test(bus/bus_load RUN_SERIAL TRUE TIMEOUT 200)
pta_integration_test(bus/bus_limits)
pta_integration_test(bus/sender_discipline)
pta_integration_test(bus/value_names RUN_SERIAL TRUE)
pta_integration_test(bus/log2asc_reads_frames_log)
pta_integration_test(root_cause)
pta_integration_test(diagnosis/compensation_loop TIMEOUT 900)
pta_integration_test(commands/compare TIMEOUT 300)
pta_integration_test(commands/log_replay)
pta_integration_test(forged_valve_after_kill RUN_SERIAL TRUE)
pta_integration_test(rig_path RUN_SERIAL TRUE)
pta_integration_test(untrusted_input TIMEOUT 300)
pta_integration_test(judged_whole RUN_SERIAL TRUE TIMEOUT 300)
pta_integration_test(stalled_rig RUN_SERIAL TRUE)
# A client host that vanishes: a veth pair between two network namespaces (root, as ci/test runs).
add_test(NAME integration.half_open_client
         COMMAND unshare -n /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/bus/half_open_client.py ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(integration.half_open_client PROPERTIES LABELS integration TIMEOUT 120
                     ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
# Small output folders on tmpfs, mounted in a mount namespace of the test's own (root, as ci/test runs).
add_test(NAME integration.disk_full
         COMMAND unshare -m /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/disk_full.py ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(integration.disk_full PROPERTIES LABELS integration TIMEOUT 180
                     ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")

# The scenario library: each scenario runs end to end against the emulator, reports checked, HTML rendered by Chromium.
function(pta_scenario_test name)
  add_test(NAME scenario.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/commands/scenario_reports.py
                   ${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml ${CMAKE_CURRENT_BINARY_DIR}/scenario-${name} ${ARGN})
  set_tests_properties(scenario.${name} PROPERTIES LABELS "integration;scenario" TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR}")
endfunction()
pta_scenario_test(paper_fig7)
pta_scenario_test(paper_fig7_antiwindup)
pta_scenario_test(saturation_inflation)
pta_scenario_test(saturation_deflation)

# A deliberately wrong controller build (feedback sign flipped) must be rejected by the right check.
add_executable(pta-controller-wrong-sign ${PROJECT_SOURCE_DIR}/controller/main.cpp
               ${PROJECT_SOURCE_DIR}/controller/controller.cpp)
target_compile_definitions(pta-controller-wrong-sign PRIVATE PTA_FEEDBACK_SIGN=-1)
target_link_libraries(pta-controller-wrong-sign PRIVATE pta_controller_node pta_controller_file pta_transport pta_program)
add_test(NAME scenario.paper_fig7_rejects_a_wrong_controller_build
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/commands/scenario_reports.py
                 ${PROJECT_SOURCE_DIR}/scenarios/paper_fig7.yaml ${CMAKE_CURRENT_BINARY_DIR}/scenario-wrong-sign
                 --expect-fail "move 1: max_tracking_error" --controller-build $<TARGET_FILE:pta-controller-wrong-sign>)
set_tests_properties(scenario.paper_fig7_rejects_a_wrong_controller_build PROPERTIES LABELS "integration;scenario" TIMEOUT 600
                     ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR}")
foreach(fault frame_loss sensor_dropout supply_drop leak)
  pta_scenario_test(fault_${fault})
endforeach()
# The controller dies mid-move: the run fails on that process, and the valve watchdog check passes.
pta_scenario_test(fault_controller_killed --expect-fail "process controller build")

# Every scenario of the library with a fault or hidden effect must FAIL with it removed (run --without-faults, which
# refuses a scenario that has none): found by globbing, so a new scenario is covered without a line here.
set(PTA_SCENARIOS_WITHOUT_FAULTS saturation_deflation) # deflation: the exhaust limits it, no effect is hidden
file(GLOB PTA_LIBRARY_SCENARIOS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenarios/*.yaml)
foreach(path ${PTA_LIBRARY_SCENARIOS})
  get_filename_component(name ${path} NAME_WE)
  if(name IN_LIST PTA_SCENARIOS_WITHOUT_FAULTS)
    continue()
  endif()
  add_test(NAME scenario.${name}.fails_without_its_fault
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fails_without_fault.py ${path}
                   ${CMAKE_CURRENT_BINARY_DIR}/without-fault-${name})
  set_tests_properties(scenario.${name}.fails_without_its_fault PROPERTIES LABELS "integration;scenario" TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR}")
endforeach()

# Diagnosis must find an effect hidden in a closed-loop recording (tests/integration/diagnosis/diagnosis.py): each candidate
# effect at a seeded magnitude, Stribeck friction behind the Coulomb candidate, none in 9 of 10 clean recordings, two
# effects at once, and the extended plant file reproducing the recording. The nightly draws new seeds
# (PTA_DIAGNOSIS_SEED=random).
function(pta_diagnosis_test name)
  add_test(NAME diagnosis.${name}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/diagnosis.py ${ARGN}
                   ${CMAKE_CURRENT_BINARY_DIR}/diagnosis-${name})
  set_tests_properties(diagnosis.${name} PROPERTIES LABELS "integration;diagnosis" TIMEOUT 600
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
endfunction()
# diagnosis.finds_NAME, one for each candidate its declaration gives test magnitudes: listed from the declarations
# when ctest starts (diagnosis/discover.cmake), so a new candidate needs no line here.
set(PTA_DIAGNOSIS_DISCOVERY ${CMAKE_CURRENT_BINARY_DIR}/diagnosis_discovery.cmake)
file(GENERATE OUTPUT ${PTA_DIAGNOSIS_DISCOVERY} CONTENT
"set(CANDIDATES \"$<TARGET_FILE:pta-test-candidates>\")
set(PYTHON /usr/bin/python3)
set(SCRIPT \"${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/diagnosis.py\")
set(OUT \"${CMAKE_CURRENT_BINARY_DIR}\")
set(ENVIRONMENT \"PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}\")
include(\"${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/discover.cmake\")
")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${PTA_DIAGNOSIS_DISCOVERY})
pta_diagnosis_test(names_coulomb_behind_stribeck_friction stribeck)
pta_diagnosis_test(finds_nothing_in_9_of_10_clean_recordings none)
pta_diagnosis_test(names_two_effects_at_once two)
pta_diagnosis_test(diagnoses_across_gaps gaps)
# Two or three effects hidden at once from different parts of the rig (load, gas, valve, sensors): named together.
foreach(mixture load_leak:mass_error,leak_conductance
        load_exhaust_pressure_lag:mass_error,exhaust_conductance_error,pressure_sensor_lag
        dead_volume_spool_lag:dead_volume,spool_lag
        pressure_offset_heat_stiffness:pressure_offset,heat_time_constant,stiffness_error)
  string(REPLACE ":" ";" parts ${mixture})
  list(GET parts 0 name)
  list(GET parts 1 effects)
  pta_diagnosis_test(finds_mixture_${name} mixture ${effects})
endforeach()
pta_diagnosis_test(extended_plant_reproduces_the_recording extended)
pta_diagnosis_test(ambiguous_between_stiffness_and_force_gain_quasi_statically quasi_static)
add_test(NAME diagnosis.refuses_bad_input
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/diagnosis_bad_input.py
                 ${CMAKE_CURRENT_BINARY_DIR}/diagnosis-bad-input)
set_tests_properties(diagnosis.refuses_bad_input PROPERTIES LABELS "integration;diagnosis" TIMEOUT 300
                     ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
# A rig simulated independently in Python (its own integration, friction and leak laws, fractional valve delay and
# controller): diagnosis must not be tuned to its own emulator.
foreach(case none friction breakaway leak delay position_friction sensor_backlash heavy_load small_inflow dead_volume
        pressure_sensor_lag mixture_load_inflow mixture_light_load_position_filter_exhaust
        mixture_dead_volume_pressure_lag mixture_load_inflow_pressure_lag mixture_exhaust_delay
        mixture_load_position_friction gaps_1khz gaps_500hz supply_drift)
  add_test(NAME diagnosis.foreign_rig_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/diagnosis/foreign_rig.py ${case}
                   ${CMAKE_CURRENT_BINARY_DIR}/diagnosis-foreign-${case})
  set_tests_properties(diagnosis.foreign_rig_${case} PROPERTIES LABELS "integration;diagnosis" TIMEOUT 300
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
endforeach()

# A harness interrupted (SIGINT, SIGTERM) or killed (SIGKILL) mid-run: no process of the run survives 1 s, and an
# interrupted run's report says so and shows the valve closed (tests/integration/interrupted_run.py).
foreach(case sigint sigterm sigkill)
  add_test(NAME integration.interrupted_run_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/interrupted_run.py ${case}
                   ${CMAKE_CURRENT_BINARY_DIR}/interrupted-${case})
  set_tests_properties(integration.interrupted_run_${case} PROPERTIES LABELS integration TIMEOUT 120
                       ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};PTA_BUILD=${PROJECT_BINARY_DIR};PTA_SOURCE=${PROJECT_SOURCE_DIR}")
endforeach()
