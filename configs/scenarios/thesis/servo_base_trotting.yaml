# Thesis experiment: decoupled visual servoing with the base trotting. Once the bottle is found
# the base trots towards it (Walk, no alignment first) while joints 5-7 keep it centred. Ends
# "done" when the end-effector is ee_object_distance (0.60 m) from it.
name: servo_base_trotting
seed: 1
duration: 90
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
mission: {tree: configs/trees/experiments/walk.xml, expect: done}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [2.6, 0.5, 0.11]}
