# Bad scenario for sim/scenario/test: Motion segments overlapping in time.
name: motion_overlap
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
    motion:
      - {t: 20.0, v: [0, 0.3, 0], for: 2.0}
      - {t: 21.0, v: [0, -0.3, 0], for: 2.0}
