# Broken on purpose: the move's target lies beyond a 100 mm chamber's travel limit (tests/CMakeLists.txt).
name: beyond_travel
plant: ../../../scenarios/plants/pta200-geometry.yaml
move: {from: 0.018, to: 0.040}
pressures: [50000]
geometries:
  - {name: short, width: 0.2, length: 0.1}
