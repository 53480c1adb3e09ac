# Thesis experiment: decoupled visual servoing with the base standing. The bottle is straight
# ahead, so once found the Align unit's base yaw has nothing to do: the wrist moves to its circle
# point (joints 1, 2, 4) while joints 5-7 keep the bottle centred. Ends "done" when aligned.
# Plot the image error with tools/sag plot <run>/bus.lcmlog.
name: servo_base_standing
seed: 1
duration: 60
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
mission: {tree: configs/trees/experiments/align.xml, expect: done}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.8, 0.0, 0.11]}
