# Bad scenario for sim/scenario/test: Both rpy and yaw of one object.
name: randomize_yaw_and_rpy
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60]}}
target: {class: bottle}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
randomize:
  bottle1.pose.rpy: [[0, 0, 0], [0, 0, 1]]
  bottle1.pose.yaw: [0, 1]
