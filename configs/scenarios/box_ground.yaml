# A blue 0.06 x 0.06 x 0.12 m box standing on the ground ahead and to the left.
name: box_ground
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: box}
objects:
  - name: box1
    class: box
    shape: box
    size: {x: 0.06, y: 0.06, z: 0.12}
    mass: 0.2
    friction: 0.9
    color: [30, 60, 200]
    pose: {xyz: [1.6, 0.8, 0.06]}
