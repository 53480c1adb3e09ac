# Bad scenario for sim/scenario/test: NaN in a pose.
name: nan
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
    pose: {xyz: [1.6, .nan, 0.11]}
