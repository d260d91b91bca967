# Geometry qualification (pta-harness qualify; fields: docs/qualify-file.md): four chambers on the reference rig's
# load, valve and supply, with the reference chamber's fabric (strain), tubing (dead volume) and pressure range.
name: geometries
plant: ../plants/pta200-geometry.yaml
move: {from: 0.018, to: 0.026}                     # m: the paper's Fig. 7 move, inflation and back
pressures: [20000, 40000, 60000, 80000, 100000]    # Pa relative: static travel at each
feasibility_threshold: 0.8                          # of the valve's flow (paper section 5.3)
geometries:
  - {name: 200x200, width: 0.2, length: 0.2}
  - {name: 300x200, width: 0.3, length: 0.2}
  - {name: 200x400, width: 0.2, length: 0.4}
  - {name: 2x200x200, width: 0.2, length: 0.2, chambers: 2}
