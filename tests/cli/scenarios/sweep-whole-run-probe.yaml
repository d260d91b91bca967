# Broken on purpose: a whole-run check among a sweep's per-move probes (tests/CMakeLists.txt).
name: sweep_whole_run_probe
plant: ../../../scenarios/plants/pta200.yaml
controller: ../../../scenarios/controllers/paper.yaml
sweep:
  direction: deflation
  between: [0.018, 0.026]
  durations: [1.0, 0.8]
  each_move:
    - {check: pressure_below, below: 90000}
  shortest_at_most: 0.8
