# Four 3-DoF HyQ legs: HAA (hip abduction/adduction), HFE (hip flexion/extension),
# KFE (knee flexion/extension). Source: iit-DLSLab hyq-description and yarf/hyq.yarf.
#
# Frames (all parallel to B when the joint angles are zero, x forward, y left, z up):
#   hip link frame   = HAA joint frame: origin at haa_position in B, rotated by q_haa about haa_axis
#   upper link frame = HFE joint frame: origin at [0, 0, -hfe_offset] in the hip frame,
#                      rotated by q_hfe about hfe_axis
#   lower link frame = KFE joint frame: origin at [0, 0, -upper_leg_length] in the upper frame,
#                      rotated by q_kfe about kfe_axis
#   foot centre      = [0, 0, -lower_leg_length] in the lower frame (sphere of foot_radius)
# With these axes the reference home posture gives the reference foot positions
# (+-0.367, +-0.323, -0.574) in B.
#
# Masses and CoMs are the reference values, re-expressed in the frames above (the vendor's link
# x axis runs along the link, here -z). The hip CoM sits along the HAA axis towards the trunk
# centre and the upper-leg CoM's 26 mm side offset points towards the knee; both signs are our
# assumption. The reference has no leg inertias: we use solid cylinders (hip: along x,
# r = 0.06 m, l = 0.20 m; upper: along z, r = 0.04 m, l = 0.35 m; lower: along z, r = 0.025 m,
# l = 0.341 m), I_axis = m r^2 / 2, I_other = m (3 r^2 + l^2) / 12.
hfe_offset: 0.08
upper_leg_length: 0.35
lower_leg_length: 0.341
foot_radius: 0.02175
effort_limit: 150.0      # N*m, every leg joint (one source comment says 120)
velocity_limit: 12.0     # rad/s

# Link descriptions shared by the front and the hind legs (YAML anchors, used by the legs
# below; the loader checks them like any link).
shared_links:
  front_hip: &front_hip
    name: hip
    inertial:
      mass: 2.93
      com: [-0.16931, 0.0, -0.04263]
      inertia: {ixx: 0.005274, iyy: 0.012403, izz: 0.012403, ixy: 0, ixz: 0, iyz: 0}
    shapes:
      - {type: cylinder, radius: 0.06, length: 0.20, pose: {xyz: [-0.10, 0, 0], rpy: [0, 1.5707963267948966, 0]},
         color: [0.35, 0.35, 0.38, 1.0], collision: false}
      - {type: box, size: [0.08, 0.08, 0.10], pose: {xyz: [0, 0, -0.04], rpy: [0, 0, 0]},
         color: [0.35, 0.35, 0.38, 1.0]}
  hind_hip: &hind_hip
    name: hip
    inertial:
      mass: 2.93
      com: [0.16931, 0.0, -0.04263]
      inertia: {ixx: 0.005274, iyy: 0.012403, izz: 0.012403, ixy: 0, ixz: 0, iyz: 0}
    shapes:
      - {type: cylinder, radius: 0.06, length: 0.20, pose: {xyz: [0.10, 0, 0], rpy: [0, 1.5707963267948966, 0]},
         color: [0.35, 0.35, 0.38, 1.0], collision: false}
      - {type: box, size: [0.08, 0.08, 0.10], pose: {xyz: [0, 0, -0.04], rpy: [0, 0, 0]},
         color: [0.35, 0.35, 0.38, 1.0]}
  front_upper: &front_upper
    name: upper_leg
    inertial:
      mass: 2.638
      com: [-0.02625, 0.0, -0.15074]
      inertia: {ixx: 0.027985, iyy: 0.027985, izz: 0.0021104, ixy: 0, ixz: 0, iyz: 0}
    shapes:
      - {type: capsule, radius: 0.04, length: 0.27, pose: {xyz: [0, 0, -0.175], rpy: [0, 0, 0]},
         color: [0.80, 0.45, 0.10, 1.0]}
  hind_upper: &hind_upper
    name: upper_leg
    inertial:
      mass: 2.638
      com: [0.02625, 0.0, -0.15074]
      inertia: {ixx: 0.027985, iyy: 0.027985, izz: 0.0021104, ixy: 0, ixz: 0, iyz: 0}
    shapes:
      - {type: capsule, radius: 0.04, length: 0.27, pose: {xyz: [0, 0, -0.175], rpy: [0, 0, 0]},
         color: [0.80, 0.45, 0.10, 1.0]}
  lower: &lower
    name: lower_leg
    inertial:
      mass: 0.881
      com: [0.0, 0.00004, -0.1254]
      inertia: {ixx: 0.008675, iyy: 0.008675, izz: 0.000275, ixy: 0, ixz: 0, iyz: 0}
    shapes:
      - {type: capsule, radius: 0.025, length: 0.27, pose: {xyz: [0, 0, -0.16], rpy: [0, 0, 0]},
         color: [0.30, 0.30, 0.30, 1.0]}
      # The foot: the only leg shape meant to touch the ground.
      - {type: sphere, radius: 0.02175, pose: {xyz: [0, 0, -0.341], rpy: [0, 0, 0]},
         color: [0.10, 0.10, 0.10, 1.0]}

# Joint limits (rad): HAA [-70, 25] deg; front HFE [-50, 70], KFE [-140, -20];
# hind HFE [-70, 50], KFE [20, 140]. Home posture from yarf/hyq.yarf. Order LF, RF, LH, RH.
legs:
  - name: lf
    haa_position: [0.3735, 0.207, 0.0]
    haa_axis: [-1, 0, 0]     # negative q_haa swings the left feet outwards (+y)
    hfe_axis: [0, 1, 0]
    kfe_axis: [0, 1, 0]
    haa_limit: {lower: -1.2217304763960306, upper: 0.4363323129985824}
    hfe_limit: {lower: -0.8726646259971648, upper: 1.2217304763960306}
    kfe_limit: {lower: -2.443460952792061, upper: -0.3490658503988659}
    home_q: [-0.2, 0.75, -1.5]
    hip: *front_hip
    upper: *front_upper
    lower: *lower
  - name: rf
    haa_position: [0.3735, -0.207, 0.0]
    haa_axis: [1, 0, 0]      # negative q_haa swings the right feet outwards (-y)
    hfe_axis: [0, 1, 0]
    kfe_axis: [0, 1, 0]
    haa_limit: {lower: -1.2217304763960306, upper: 0.4363323129985824}
    hfe_limit: {lower: -0.8726646259971648, upper: 1.2217304763960306}
    kfe_limit: {lower: -2.443460952792061, upper: -0.3490658503988659}
    home_q: [-0.2, 0.75, -1.5]
    hip: *front_hip
    upper: *front_upper
    lower: *lower
  - name: lh
    haa_position: [-0.3735, 0.207, 0.0]
    haa_axis: [-1, 0, 0]
    hfe_axis: [0, 1, 0]
    kfe_axis: [0, 1, 0]
    haa_limit: {lower: -1.2217304763960306, upper: 0.4363323129985824}
    hfe_limit: {lower: -1.2217304763960306, upper: 0.8726646259971648}
    kfe_limit: {lower: 0.3490658503988659, upper: 2.443460952792061}
    home_q: [-0.2, -0.75, 1.5]
    hip: *hind_hip
    upper: *hind_upper
    lower: *lower
  - name: rh
    haa_position: [-0.3735, -0.207, 0.0]
    haa_axis: [1, 0, 0]
    hfe_axis: [0, 1, 0]
    kfe_axis: [0, 1, 0]
    haa_limit: {lower: -1.2217304763960306, upper: 0.4363323129985824}
    hfe_limit: {lower: -1.2217304763960306, upper: 0.8726646259971648}
    kfe_limit: {lower: 0.3490658503988659, upper: 2.443460952792061}
    home_q: [-0.2, -0.75, 1.5]
    hip: *hind_hip
    upper: *hind_upper
    lower: *lower
