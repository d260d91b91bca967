# For tests/integration/commands/nightly_shards.py: a threshold no controller meets, so the scenario fails.
name: quick_fail
plant: ../../scenarios/plants/pta200.yaml
controller: ../../scenarios/controllers/paper.yaml
target: inproc
duration: 1.5
moves:
  - {at: 0.2, target: 0.022, duration: 1.0}
checks:
  - {check: max_tracking_error, move: 1, below: 1.0e-9}
