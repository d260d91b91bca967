# The controller build dies mid-move (SIGKILL). The rig's valve watchdog must close the valve within 60 ms; the run
# fails, and its report says which process died, when, and what the valve did.
name: fault_controller_killed
description: The controller is killed at t = 1.5 s, in the middle of a 2 s move; the valve watchdog closes the valve.
plant: plants/pta200.yaml
controller: controllers/paper.yaml
clock: real_time
expect_failure: {testcase: process controller build, cause: controller_killed}   # the nightly passes it when exactly this fails, for this cause
duration: 3.0
emulator:
  kill_controller_at: 1.5
moves:
  - {at: 0.5, target: 0.026, duration: 2.0}
checks:
  - {check: safe_state_within, below: 0.06}
  - {check: pressure_below, below: 90000}
