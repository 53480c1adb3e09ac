# Bad scenario for sim/scenario/test: the nominal layout is fine, but seed 3 draws the bottle
# into the table (the example of the schema, with seed 3).
name: randomize_overlap
seed: 3
duration: 120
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
    pose: {xyz: [1.6, 0.8, 0.11], rpy: [0, 0, 0]}
    static: false
    motion:
      - {t: 20.0, v: [0.0, 0.3, 0.0], for: 2.0}
  - name: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.45}
    static: true
    color: [120, 90, 60]
    pose: {xyz: [2.0, -1.0, 0.225]}
randomize:
  bottle1.pose.xyz: [[1.0, -2.0, 0.11], [2.5, 2.0, 0.11]]
