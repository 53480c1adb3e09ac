# Suite: a box on a 0.45 m table, left of the robot, near the table's edge on the robot's
# side; position on the table random, start yaw +-0.3 rad.
name: box_table_left
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: box}
objects:
  - name: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.45}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [0.7, 1.9, 0.225]}
  - name: box1
    class: box
    shape: box
    size: {x: 0.05, y: 0.07, z: 0.12}
    mass: 0.2
    friction: 0.9
    color: [30, 60, 200]
    pose: {xyz: [0.7, 1.715, 0.51]}
randomize:
  box1.pose.xyz: [[0.5, 1.68, 0.51], [0.9, 1.75, 0.51]]
  box1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
