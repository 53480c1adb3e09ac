# Arm controller (procs/arm_controller, libs/arm_control). Every key is optional; the values here
# are the defaults of ArmControlConfig. SI units; azimuths in the arm base frame A
# (0 = straight ahead, + = left).

# ---- timing, robot clock
detection_timeout: 0.3      # s: older DETECTIONS stop the servoing term and the base units
detection_future_tolerance: 0.001   # s a detection may be ahead (more: a reset clock, unused)
sag_command_timeout: 0.5    # s: older SAG_COMMAND -> hold the arm, stand (MODE_NO_COMMAND)
dt: 0.001                   # s, controller period

# ---- postures and joint PD (Home Posture Arm Joints, holds)
# Search posture: the vendor home [0, 0.26, 3.14, -2.27, 0, 0.96, 1.57] with joint 6 at 0.26 so
# the camera looks about 40 deg down-forward (ground seen from about 1.3 m ahead).
home_q: [0, 0.26, 3.14, -2.27, 0, 0.26, 1.57]
# Near search posture (ARM_LOOK_NEAR): home_q with joint 6 at -0.45, the camera almost straight
# down: the ground 0.7-1.3 m ahead of the base centre, below home_q's view.
near_q: [0, 0.26, 3.14, -2.27, 0, -0.45, 1.57]
joint_kp: [200, 200, 120, 120, 25, 25, 12]
joint_kd: [20, 20, 10, 10, 2, 2, 1]
joint_tolerance: 0.03
joint_speed_tolerance: 0.1
# Joint-space PD units go to the driver's joint PD (same law, implicit damping at 1 kHz).
joint_pd_in_driver: true
# Implicit damping on Cartesian-controlled joints, in the driver's 1 kHz loop with a fresh state.
# Joint 7 (the light last link and the gripper) takes most of it there, not in the pose
# impedance's rotation damping: that one acts through the controller's torque, a state and a
# datagram late, and in real time (latency up to 7 ms) it drove joint 7 into a ±9 N m limit
# cycle at about 25 Hz that spun the wrist and threw the lifted bottle (3 of 5 runs).
driver_damping: [2, 2, 2, 2, 0.3, 0.3, 0.5]

# ---- wrist Cartesian impedance, joints 1, 2, 4 (joint 3 held)
wrist_kp: 800
wrist_kd: 60
wrist_speed: 0.2
wrist_tolerance: 0.02
wrist_left_limit: 1.75      # rad; the wrist stays above the trunk's front half at the limits
wrist_right_limit: -1.75
wrist_circle_rate: 0.4      # rad/s
azimuth_tolerance: 0.05

# ---- end-effector orientation impedance, joints 5, 6, 7
ee_kp: 12
ee_kd: 1.0
look_down_angle: 0.70       # rad below the horizon (sets the EE height about the wrist)
look_back_angle: 1.6        # rad beyond the wrist azimuth
look_back_rate: 0.5
ee_tolerance: 0.06

# ---- grasp
wrist_above_grasp: 0.25
min_wrist_radius: 0.35
min_wrist_height: 0.0
pose_kp_position: 600
pose_kd_position: 50
pose_kp_rotation: 25
pose_kd_rotation: 1.0       # halved for joint 7 (driver_damping above)
null_kp: 4
null_kd: 1.0
pose_pinv_damping: 0.02     # damping of the tool Jacobian's pseudo-inverse
grasp_speed: 0.08
grasp_turn_until: 0.7             # the hand has turned to the grasp 70 % of the way to the pre-grasp
grasp_final_speed_fraction: 0.5   # pre-grasp -> grasp at this fraction of grasp_speed
grasp_rise_first: 0.01            # a tool more than 1 cm below the pre-grasp rises to its height first
grasp_position_tolerance: 0.015
grasp_orientation_tolerance: 0.08
# The final approach starts once the tool is at the pre-grasp (or after the wait): a lagging
# impedance would otherwise start it from behind and cut the corner into the object.
pregrasp_position_tolerance: 0.012
pregrasp_orientation_tolerance: 0.10
pregrasp_max_wait: 2.0
grasp_restart_distance: 1.0e-6   # m: a command grasp that moved more restarts the path
grasp_shift_distance: 0.03       # m: ... unless it moved this little, position only: the path shifts

# ---- base reference generators
maintain_kp: 1.0
yaw_kp: 1.5
max_yaw_rate: 0.5
yaw_tolerance: 0.03
forward_kp: 1.0
max_forward_speed: 0.3
max_backward_speed: 0.1
distance_tolerance: 0.02
workspace_reach: 0.50       # m: pre-grasp between min_reach and this from A in the base xy plane
min_reach: 0.30
max_grasp_bearing: 0.35     # rad: the base turns until the pre-grasp is this close to ahead of A
# Grasp stance (BASE_ADJUST_PITCH): from 0.596 m the arm cannot reach below about 0.2 m, so
# grasps lower than crouch_below (m above the ground) crouch the trunk and pitch it nose-down.
crouch_below: 0.35
crouch_height: 0.46
pitch_per_metre: 2.0
max_pitch: 0.3
pitch_tolerance: 0.08       # rad: the trunk settles within about 0.06 of the command with the arm out
height_tolerance: 0.025
default_ee_object_distance: 0.60   # m, BASE_MOVE_FORWARD_DISTANCE when SAG_COMMAND gives none

# ---- gripper
gripper_open_opening: 0.085
default_grip_force: 40
min_grip_force: 20
max_grip_force: 235
object_min_opening: 0.005
grip_stall_force: 1.0       # N: stalled fingers report more than this (held-object detection)
grasp_width_margin: 0.02    # m beyond the grasp's width for GRIPPER_POSITION

# ---- limits, stale state
torque_margin: 1.0
hold_kp: 30
hold_kd: 4

# ---- visual servoing (IBVS on joints 5, 6, 7)
servo:
  gain: 2.0
  pinv_damping: 0.001
  max_joint_rate: 1.0
  max_target_lead: 0.25
  default_depth: 1.0
  feature_space_mapping: true
  kp: [25, 25, 12]
  kd: [2.0, 2.0, 1.0]
  reached_error: 0.03
