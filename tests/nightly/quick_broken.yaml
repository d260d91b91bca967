# For tests/integration/commands/nightly_shards.py: an unknown field, so the scenario does not load.
name: quick_broken
plant: ../../scenarios/plants/pta200.yaml
controller: ../../scenarios/controllers/paper.yaml
target: inproc
duration: 1.5
colour: blue
