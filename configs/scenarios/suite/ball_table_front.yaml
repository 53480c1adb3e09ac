# Suite: a ball on a 0.40 m table, front of the robot, near the table's edge on the robot's
# side; position on the table random, start yaw +-0.3 rad.
name: ball_table_front
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: ball}
objects:
  - name: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.4}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [2.1, 0.3, 0.200]}
  - name: ball1
    class: ball
    shape: sphere
    size: {radius: 0.04}
    mass: 0.1
    friction: 0.9
    color: [30, 180, 40]
    pose: {xyz: [1.84, 0.3, 0.44]}
randomize:
  ball1.pose.xyz: [[1.8, 0.15, 0.44], [1.88, 0.45, 0.44]]
  robot.base.yaw: [-0.3, 0.3]
