# For tests/integration/commands/nightly_shards.py: fails the check it expects to fail, and only that one.
name: quick_expected_failure
plant: ../../scenarios/plants/pta200.yaml
controller: ../../scenarios/controllers/paper.yaml
target: inproc
duration: 1.5
expect_failure: {testcase: "move 1: max_tracking_error", cause: check_failed}
moves:
  - {at: 0.2, target: 0.022, duration: 1.0}
checks:
  - {check: max_tracking_error, move: 1, below: 1.0e-9}
  - {check: travel_within, range: [0.005, 0.065]}
