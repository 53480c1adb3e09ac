# Suite: a ball on the ground left of the robot and a second ball (a distractor of the
# same class) at least 1.5 m farther away; the near one is the target (SIM_TRUTH judges it).
name: ball_left_distractor
seed: 1
duration: 90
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
    pose: {xyz: [0.6, 1.5, 0.04]}
  - name: ball2
    class: ball
    shape: sphere
    size: {radius: 0.04}
    mass: 0.1
    friction: 0.9
    color: [30, 180, 40]
    pose: {xyz: [1.0, 3.55, 0.04]}
randomize:
  ball1.pose.xyz: [[0.2, 1.2, 0.04], [1.0, 1.8, 0.04]]
  robot.base.yaw: [-0.3, 0.3]
  ball2.pose.xyz: [[0.5, 3.3, 0.04], [1.5, 3.8, 0.04]]
