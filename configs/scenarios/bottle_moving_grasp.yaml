# The target slides away during the grasp phase (issue 16 item 8): the bottle, 1.8 m in front,
# slides 0.3 m to the robot's left from 9 s, while the base is being placed for the grasp, and
# stops upright. The grasp phase must notice, approach it again at its new place and grasp it,
# never closing on the spot it left.
name: bottle_moving_grasp
seed: 1
duration: 90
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
    pose: {xyz: [1.8, 0.0, 0.11]}
    motion:
      - {t: 9.0, v: [0.0, 0.15, 0.0], for: 2.0}
