# Trunk controller (libs/locomotion, procs/trunk_controller). Units SI.
rate_hz: 250                 # on the robot clock; the simulator's lockstep expects 250

gait:
  period: 0.5                # s per trot cycle
  duty_factor: 0.6           # stance share; > 0.5 gives a short four-foot phase at each switch

swing:
  height: 0.10               # m apex of the swing bump
  capture_gain: 0.08         # s, Raibert k on (v - v_des)
  max_step: 0.25             # m, foothold offset from the nominal place, at most

base:                        # PD in the yaw-aligned frame (x forward, y left, z up)
  kp_position: [60, 60, 200]       # 1/s^2 (times the whole robot's mass)
  kd_position: [15, 15, 30]        # 1/s
  kp_orientation: [600, 900, 400]  # N m/rad: roll, pitch, yaw
  kd_orientation: [60, 90, 60]     # N m s/rad
  max_position_error: 0.10   # m, how far the horizontal reference may lead the robot
  max_yaw_error: 0.25        # rad

qp:
  friction: 0.6              # inscribed pyramid; the ground has 0.8
  min_normal_force: 10       # N per stance foot
  max_normal_force: 1000     # N per stance foot
  force_weight: 1.0
  torque_weight: 10.0
  regularization: 1.0e-4
  max_iterations: 60

legs:
  swing_kp: 400              # N m/rad
  swing_kd: 12               # N m s/rad
  stance_kp: 300             # lighter than swing: the QP carries the robot, the PD keeps the feet
  stance_kd: 20
  damping_kd: 20             # damping mode (kp = 0, tau_ff = 0)
  # Fold tau_ff into q_des (q_des += tau_ff / kp): the same torque law, applied by the
  # simulator's implicit joint motor instead of as an explicit torque.
  implicit_feedforward: false
  # N, internal lateral force per foot while standing on four (the ground pushes each foot
  # towards the centre line; left and right cancel in force and moment). Without it the feet
  # creep inwards in ODE by ~1 mm/s while standing; 40 N brings that to ~0.1 mm/s.
  stance_squeeze: 40

safety:
  stale_timeout: 0.05        # s on the robot clock, state and command
  fall_tilt: 0.6             # rad roll or pitch
  fall_height: 0.30          # m trunk above ground

limits:
  nominal_height: 0.596      # m, for body_height <= 0 (configs/robot/trunk.yaml)
  min_height: 0.45
  max_height: 0.65
  max_vx: 0.6
  max_vy: 0.3
  max_yaw_rate: 0.8
  max_roll: 0.2
  max_pitch: 0.3
  height_rate: 0.15          # m/s
  attitude_rate: 0.4         # rad/s
  accel: 1.0                 # m/s^2
  yaw_accel: 2.0             # rad/s^2
