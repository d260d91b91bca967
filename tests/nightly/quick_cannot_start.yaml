# For tests/integration/commands/nightly_shards.py: loads, but cannot start: the plant rests at 150 mm at no pressure of its
# maps' range, which the run finds as it sets up the rig. An error (the run judged nothing), not a failure.
name: quick_cannot_start
plant: ../../scenarios/plants/pta200.yaml
controller: ../../scenarios/controllers/paper.yaml
target: inproc
duration: 1.5
initial_position: 0.15
moves:
  - {at: 0.2, target: 0.022, duration: 1.0}
checks:
  - {check: max_tracking_error, move: 1, below: 0.0002}
