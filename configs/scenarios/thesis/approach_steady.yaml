# Thesis experiment: approach to a steady object. Search, align, then trot until the
# end-effector is 0.60 m from the bottle (base xy). Ends "done" there.
name: approach_steady
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
mission: {tree: configs/trees/experiments/approach.xml, expect: done}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [2.8, 0.6, 0.11]}
