# The red bottle standing on a 0.45 m table ahead of the robot (bottom on the table top).
name: bottle_table
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
objects:
  - name: table
    class: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.45}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [1.9, 0.3, 0.225]}
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.7, 0.4, 0.56]}   # 0.45 table top + 0.11 half length
