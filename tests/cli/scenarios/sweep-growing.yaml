# Broken on purpose: the sweep's durations grow at item 2 (tests/CMakeLists.txt).
name: sweep_growing
plant: ../../../scenarios/plants/pta200.yaml
controller: ../../../scenarios/controllers/paper.yaml
sweep:
  direction: inflation
  between: [0.018, 0.026]
  durations: [1.0, 0.8, 0.9]
  each_move:
    - {check: max_tracking_error, below: 0.0002}
  shortest_at_most: 0.8
