# Approach to a moving object: the bottle slides 0.6 m to the left at 20 s, then 1.2 m to the
# right at 30 s (kinematic segments, world velocity), and stays.
name: bottle_moving
seed: 1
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
    pose: {xyz: [1.8, 0.0, 0.11]}
    motion:
      - {t: 20.0, v: [0.0, 0.3, 0.0], for: 2.0}
      - {t: 30.0, v: [0.0, -0.3, 0.0], for: 4.0}
