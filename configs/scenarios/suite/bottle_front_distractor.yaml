# Suite: a bottle on the ground front of the robot and a second bottle (a distractor of the
# same class) at least 1.5 m farther away; the near one is the target (SIM_TRUTH judges it).
name: bottle_front_distractor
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
  - name: bottle2
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [3.7, 0.0, 0.11]}
randomize:
  bottle1.pose.xyz: [[1.4, -0.4, 0.11], [2.2, 0.4, 0.11]]
  bottle1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
  bottle2.pose.xyz: [[3.4, -1.0, 0.11], [4.0, 1.0, 0.11]]
