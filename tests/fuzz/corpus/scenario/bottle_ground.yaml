# A red bottle standing on the ground 1.6 m ahead of the robot and 0.8 m to its left.
# Schema: sim/scenario/include/quadsag/scenario/scenario.hpp.
name: bottle_ground
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
