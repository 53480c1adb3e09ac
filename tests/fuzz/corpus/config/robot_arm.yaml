# Kinova Gen3 7-DoF arm. Source: Kinovarobotics ros_kortex,
# kortex_description/arms/gen3/7dof/urdf/gen3_macro.xacro (BSD-3), as listed in robot_facts.yaml.
#
# URDF conventions: joint i's frame is at `origin` (xyz, then rpy = Rz(y) Ry(p) Rx(r)) in its
# parent link's frame and rotates about `axis` in that frame; the child link's frame is the
# joint frame. The arm base frame A is base_link's frame (mounted on the trunk by trunk.yaml).
# limit: null = continuous joint. Link inertial: mass, CoM in the link frame, inertia about the
# CoM in the link frame.
base_link: base_link
joints:
  - {name: joint_1, parent: base_link, child: shoulder_link, axis: [0, 0, 1],
     origin: {xyz: [0, 0, 0.15643], rpy: [3.141592653589793, 0, 0]},
     limit: null, velocity_limit: 1.3963, effort_limit: 39}
  - {name: joint_2, parent: shoulder_link, child: half_arm_1, axis: [0, 0, 1],
     origin: {xyz: [0, 0.005375, -0.12838], rpy: [1.5707963267948966, 0, 0]},
     limit: {lower: -2.24, upper: 2.24}, velocity_limit: 1.3963, effort_limit: 39}
  - {name: joint_3, parent: half_arm_1, child: half_arm_2, axis: [0, 0, 1],
     origin: {xyz: [0, -0.21038, -0.006375], rpy: [-1.5707963267948966, 0, 0]},
     limit: null, velocity_limit: 1.3963, effort_limit: 39}
  - {name: joint_4, parent: half_arm_2, child: forearm, axis: [0, 0, 1],
     origin: {xyz: [0, 0.006375, -0.21038], rpy: [1.5707963267948966, 0, 0]},
     limit: {lower: -2.57, upper: 2.57}, velocity_limit: 1.3963, effort_limit: 39}
  - {name: joint_5, parent: forearm, child: sph_wrist_1, axis: [0, 0, 1],
     origin: {xyz: [0, -0.20843, -0.006375], rpy: [-1.5707963267948966, 0, 0]},
     limit: null, velocity_limit: 1.2218, effort_limit: 9}
  - {name: joint_6, parent: sph_wrist_1, child: sph_wrist_2, axis: [0, 0, 1],
     origin: {xyz: [0, 0.00017505, -0.10593], rpy: [1.5707963267948966, 0, 0]},
     limit: {lower: -2.09, upper: 2.09}, velocity_limit: 1.2218, effort_limit: 9}
  - {name: joint_7, parent: sph_wrist_2, child: bracelet_link, axis: [0, 0, 1],
     origin: {xyz: [0, -0.10593, -0.00017505], rpy: [-1.5707963267948966, 0, 0]},
     limit: null, velocity_limit: 1.2218, effort_limit: 9}

# Shapes approximate the link meshes with cylinders (radius 0.04-0.045 m) spanning each link
# from its joint to the next joint; the cylinder axis is the shape frame's z.
links:
  - name: base_link
    inertial: {mass: 1.697, com: [-0.000648, -0.000166, 0.084487],
               inertia: {ixx: 0.004622, ixy: 0.000009, ixz: 0.00006, iyy: 0.004495, iyz: 0.000009, izz: 0.002079}}
    shapes:
      - {type: cylinder, radius: 0.045, length: 0.156, pose: {xyz: [0, 0, 0.078], rpy: [0, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: shoulder_link
    inertial: {mass: 1.3773, com: [-0.000023, -0.010364, -0.07336],
               inertia: {ixx: 0.00457, ixy: 0.000001, ixz: 0.000002, iyy: 0.004831, iyz: 0.000448, izz: 0.001409}}
    shapes:
      - {type: cylinder, radius: 0.045, length: 0.128, pose: {xyz: [0, 0, -0.064], rpy: [0, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: half_arm_1
    inertial: {mass: 1.1636, com: [-0.000044, -0.09958, -0.013278],
               inertia: {ixx: 0.011088, ixy: 0.000005, ixz: 0, iyy: 0.001072, iyz: -0.000691, izz: 0.011255}}
    shapes:
      - {type: cylinder, radius: 0.045, length: 0.21, pose: {xyz: [0, -0.105, -0.006], rpy: [1.5707963267948966, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: half_arm_2
    inertial: {mass: 1.1636, com: [-0.000044, -0.006641, -0.117892],
               inertia: {ixx: 0.010932, ixy: 0, ixz: -0.000007, iyy: 0.011127, iyz: 0.000606, izz: 0.001043}}
    shapes:
      - {type: cylinder, radius: 0.045, length: 0.21, pose: {xyz: [0, 0, -0.105], rpy: [0, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: forearm
    inertial: {mass: 0.9302, com: [-0.000018, -0.075478, -0.015006],
               inertia: {ixx: 0.008147, ixy: -0.000001, ixz: 0, iyy: 0.000631, iyz: -0.0005, izz: 0.008316}}
    shapes:
      - {type: cylinder, radius: 0.04, length: 0.208, pose: {xyz: [0, -0.104, -0.006], rpy: [1.5707963267948966, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: sph_wrist_1
    inertial: {mass: 0.6781, com: [0.000001, -0.009432, -0.063883],
               inertia: {ixx: 0.001596, ixy: 0, ixz: 0, iyy: 0.001607, iyz: 0.000256, izz: 0.000399}}
    shapes:
      - {type: cylinder, radius: 0.04, length: 0.106, pose: {xyz: [0, 0, -0.053], rpy: [0, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  - name: sph_wrist_2
    inertial: {mass: 0.6781, com: [0.000001, -0.045483, -0.00965],
               inertia: {ixx: 0.001641, ixy: 0, ixz: 0, iyy: 0.00041, iyz: -0.000278, izz: 0.001641}}
    shapes:
      - {type: cylinder, radius: 0.04, length: 0.106, pose: {xyz: [0, -0.053, 0], rpy: [1.5707963267948966, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
  # Bracelet with the vision module (its mass includes the camera). The gripper is added as a
  # payload on this link by the model (gripper.yaml).
  - name: bracelet_link
    inertial: {mass: 0.5, com: [0.000281, 0.011402, -0.029798],
               inertia: {ixx: 0.000587, ixy: 0.000003, ixz: 0.000003, iyy: 0.000369, iyz: -0.000118, izz: 0.000609}}
    shapes:
      - {type: cylinder, radius: 0.045, length: 0.062, pose: {xyz: [0, 0, -0.031], rpy: [0, 0, 0]},
         color: [0.75, 0.75, 0.78, 1.0]}
      - {type: box, size: [0.09, 0.025, 0.02], pose: {xyz: [0, -0.0564, -0.0585], rpy: [0, 0, 0]},
         color: [0.10, 0.10, 0.12, 1.0]}

# End-effector frame EE (the flange interface; z points out of the tool flange).
end_effector: {parent: bracelet_link, origin: {xyz: [0, 0, -0.061525], rpy: [3.141592653589793, 0, 0]}}
# Vendor "home" posture.
home_q: [0, 0.26, 3.14, -2.27, 0, 0.96, 1.57]
