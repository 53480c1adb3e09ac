# Suite: a box on the ground, behind of the robot; position and yaw random, start yaw +-0.3 rad.
# Run with several seeds: tools/sag batch configs/scenarios/suite/*.yaml --seeds 3
name: box_behind_ground
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: box}
objects:
  - name: box1
    class: box
    shape: box
    size: {x: 0.05, y: 0.07, z: 0.12}
    mass: 0.2
    friction: 0.9
    color: [30, 60, 200]
    pose: {xyz: [-1.7, 0.0, 0.06]}
randomize:
  box1.pose.xyz: [[-2.0, -0.5, 0.06], [-1.4, 0.5, 0.06]]
  box1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
