# The bottle somewhere ahead and to the left with a random yaw, a table to the right, and the
# robot's start yaw randomised. Batch runs pass other seeds on the command line.
name: bottle_random
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
success: {lift_height: 0.10, hold_time: 3.0}
camera: {resolution: 424x240, fps: 15}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11], rpy: [0, 0, 0]}
  - name: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.45}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [2.0, -1.0, 0.225]}
randomize:
  bottle1.pose.xyz: [[1.0, 0.0, 0.11], [2.5, 2.0, 0.11]]
  bottle1.pose.yaw: [-3.14159, 3.14159]
  robot.base.yaw: [-0.3, 0.3]
