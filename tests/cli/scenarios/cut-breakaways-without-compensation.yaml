# Broken on purpose: cut_breakaways is for the compensation loop's diagnosis, and this scenario has no compensation
# field (tests/CMakeLists.txt).
name: cut_breakaways_alone
plant: ../../../scenarios/plants/pta200.yaml
controller: ../../../scenarios/controllers/paper.yaml
target: emulator
clock: lockstep
initial_position: 0.018
cut_breakaways: true
duration: 1.0
moves:
  - {at: 0.1, target: 0.02, duration: 0.5}
checks:
  - {check: pressure_below, below: 90000}   # Pa
