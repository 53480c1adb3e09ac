# A green ball of radius 0.04 m on the ground ahead and to the left.
name: ball_ground
seed: 1
duration: 120
robot: {base: {xyz: [0, 0, 0.60], yaw: 0.0}}
target: {class: ball}
objects:
  - name: ball1
    class: ball
    shape: sphere
    size: {radius: 0.04}
    mass: 0.1
    friction: 0.9
    color: [30, 180, 40]
    pose: {xyz: [1.6, 0.8, 0.04]}
