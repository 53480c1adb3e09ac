# Suite: a bottle on the ground, front of the robot; position and yaw random, start yaw +-0.3 rad.
# Run with several seeds: tools/sag batch configs/scenarios/suite/*.yaml --seeds 3
name: bottle_front_ground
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
randomize:
  bottle1.pose.xyz: [[1.4, -0.4, 0.11], [2.2, 0.4, 0.11]]
  bottle1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
