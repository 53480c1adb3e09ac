# Bad scenario for sim/scenario/test: A malformed camera resolution.
name: camera_resolution
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60]}}
target: {class: bottle}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
camera: {resolution: 424*240}
