# Suite: a box on the ground front of the robot and a second box (a distractor of the
# same class) at least 1.5 m farther away; the near one is the target (SIM_TRUTH judges it).
name: box_front_distractor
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
    pose: {xyz: [1.8, 0.0, 0.06]}
  - name: box2
    class: box
    shape: box
    size: {x: 0.05, y: 0.07, z: 0.12}
    mass: 0.2
    friction: 0.9
    color: [30, 60, 200]
    pose: {xyz: [3.5, 1.2, 0.06]}
randomize:
  box1.pose.xyz: [[1.4, -0.4, 0.06], [2.2, 0.4, 0.06]]
  box1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
  box2.pose.xyz: [[3.2, 0.8, 0.06], [3.8, 1.6, 0.06]]
