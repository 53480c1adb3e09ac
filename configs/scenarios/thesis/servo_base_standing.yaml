# Thesis experiment: decoupled visual servoing with the base standing. The bottle is ahead and
# to the side; once found, the wrist moves to its servoing position (joints 1, 2, 4) while
# joints 5-7 centre the bottle in the image and the base holds its pose (ServoStanding /
# ServoTrotting in configs/trees/experiments/). Ends "done" when centred. Plot the image error
# with tools/sag plot <run>/bus.lcmlog.
name: servo_base_standing
seed: 1
duration: 60
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle}
mission: {tree: configs/trees/experiments/servo_standing.xml, expect: done}
objects:
  - name: bottle1
    class: bottle
    shape: cylinder
    size: {radius: 0.035, length: 0.22}
    mass: 0.4
    friction: 0.9
    color: [200, 30, 30]
    pose: {xyz: [1.8, 0.4, 0.11]}
