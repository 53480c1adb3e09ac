# Bad scenario for sim/scenario/test: The target class names only a static obstacle.
name: target_static
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60]}}
target: {class: table}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
  - name: table
    class: table
    shape: box
    size: {x: 0.8, y: 0.6, z: 0.45}
    static: true
    pose: {xyz: [2.0, -1.0, 0.225]}
