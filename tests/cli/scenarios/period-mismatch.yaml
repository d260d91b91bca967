# Broken on purpose: its controller file steps at 2 ms, the rig's sensor frames come every 1 ms (tests/CMakeLists.txt).
name: period_mismatch
plant: ../../../scenarios/plants/pta200.yaml
controller: controller-2ms.yaml
duration: 1.0
moves:
  - {at: 0.2, target: 0.020, duration: 0.5}
checks:
  - {check: max_tracking_error, move: 1, below: 0.0002}
