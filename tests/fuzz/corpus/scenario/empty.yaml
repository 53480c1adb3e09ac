# The full search sequence with nothing to find (thesis experiment): the supervisor is asked for
# a bottle, none exists; the run must end in a clean "not found", never a false detection.
# Two grey crates give the camera something to look at.
name: empty
seed: 1
duration: 240
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: bottle, expect_absent: true}
objects:
  - name: crate1
    shape: box
    size: {x: 0.5, y: 0.5, z: 0.4}
    static: true
    color: [110, 110, 110]
    pose: {xyz: [2.0, 1.2, 0.2], rpy: [0, 0, 0.4]}
  - name: crate2
    shape: box
    size: {x: 0.4, y: 0.6, z: 0.3}
    static: true
    color: [90, 90, 90]
    pose: {xyz: [-1.8, -1.0, 0.15]}
