# Suite: a ball on the ground, right of the robot; position random, start yaw +-0.3 rad.
# Run with several seeds: tools/sag batch configs/scenarios/suite/*.yaml --seeds 3
name: ball_right_ground
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: ball}
objects:
  - name: ball1
    class: ball
    shape: sphere
    size: {radius: 0.04}
    mass: 0.1
    friction: 0.9
    color: [30, 180, 40]
    pose: {xyz: [0.6, -1.5, 0.04]}
randomize:
  ball1.pose.xyz: [[0.2, -1.8, 0.04], [1.0, -1.2, 0.04]]
  robot.base.yaw: [-0.3, 0.3]
