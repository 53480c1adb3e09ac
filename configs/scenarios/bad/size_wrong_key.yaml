# Bad scenario for sim/scenario/test: A box given a radius.
name: size_wrong_key
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60]}}
target: {class: bottle}
objects:
  - name: bottle1
    class: bottle
    shape: box
    size: {x: 0.06, y: 0.06, radius: 0.12}
    mass: 0.4
    color: [200, 30, 30]
    pose: {xyz: [1.6, 0.8, 0.11]}
