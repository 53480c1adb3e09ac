# Thesis experiment: alignment with the object outside the wrist limits. The bottle is behind
# and to the left (about 2.5 rad): the look-back finds it, the wrist stops at its left limit and
# the base yaws the rest of the way. Ends "done" when aligned.
name: align_outside_limits
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
mission: {tree: configs/trees/experiments/align.xml, expect: done}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [-1.6, 1.2, 0.11]}
