# A scenario drawn from a distribution: a bottle or a box on a table in front of the robot,
# drawn anew for each seed (tools/sag run configs/benchmarks/draw_table_example.yaml --seed 4).
# The draw: block takes the schema of a benchmark category
# (sim/scenario/include/quadsag/scenario/distribution.hpp).
name: draw_table_example
seed: 3
draw:
  duration: 70
  robot: {yaw: [-0.3, 0.3]}
  target: {classes: {bottle: 2, box: 1}, bearing: [-0.4, 0.4], distance: [1.6, 2.1]}
  objects:
    bottle:
      shape: cylinder
      size: {radius: [0.03, 0.038], length: [0.18, 0.24]}
      mass: [0.3, 0.5]
      friction: [0.7, 1.0]
      color: [[185, 20, 20], [215, 40, 40]]
    box:
      shape: box
      size: {x: [0.045, 0.065], y: [0.06, 0.08], z: [0.1, 0.14]}
      mass: [0.15, 0.3]
      friction: [0.7, 1.0]
      color: [[25, 50, 180], [40, 70, 220]]
  table: {height: [0.4, 0.48], depth: [0.6, 0.8], width: [0.5, 0.7], edge_distance: [0.1, 0.18]}
