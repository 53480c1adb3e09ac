# Thesis experiment: the full grasp of a bottle on the ground (the CI end-to-end scenario,
# tests/e2e). The whole mission: search, align, approach, grasp; success is the bottle lifted
# 10 cm and held 3 s (SIM_TRUTH). 60 s of sim time bound a run (a grasp takes about 25-40 s).
name: grasp_bottle_ground
seed: 1
duration: 60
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
    pose: {xyz: [1.6, 0.8, 0.11]}
