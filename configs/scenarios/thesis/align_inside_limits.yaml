# Thesis experiment: alignment with the object inside the wrist limits (+-1.75 rad). The bottle
# is 45 degrees to the left: the wrist reaches the circle point towards it and the base yaws
# until the end-effector faces it. Ends "done" when aligned.
name: align_inside_limits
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
    pose: {xyz: [1.3, 1.3, 0.11]}
