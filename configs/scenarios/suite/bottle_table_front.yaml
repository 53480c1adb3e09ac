# Suite: a bottle on a 0.42 m table, front of the robot, near the table's edge on the robot's
# side; position on the table random, start yaw +-0.3 rad.
name: bottle_table_front
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
objects:
  - name: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.42}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [2.1, 0.0, 0.210]}
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.85, 0.0, 0.53]}
randomize:
  bottle1.pose.xyz: [[1.8, -0.2, 0.53], [1.9, 0.2, 0.53]]
  bottle1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
