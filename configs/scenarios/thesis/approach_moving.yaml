# Thesis experiment: approach to a moving object. The bottle slides 0.6 m to the left from 1 s
# to 7 s (while the robot aligns and walks) and then stays; the base yaw rate follows the
# end-effector's yaw error. Ends "done" at 0.60 m.
name: approach_moving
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
    pose: {xyz: [2.8, 0.0, 0.11]}
    motion:
      - {t: 1.0, v: [0.0, 0.1, 0.0], for: 6.0}
