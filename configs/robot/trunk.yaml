# HyQ-like trunk (base frame B: x forward, y left, z up, origin at the trunk's geometric centre,
# where the HAA joints sit at z = 0). Mass, CoM and inertia from iit-DLSLab hyq-description.
link:
  name: trunk
  inertial:
    mass: 58.96
    com: [0.01, 0.0, 0.00358]
    # About the CoM, in B.
    inertia: {ixx: 1.5725937, iyy: 8.5015928, izz: 9.1954911, ixy: 0.028375, ixz: -0.203139,
              iyz: -0.004462}
  shapes:
    # Collision box approximating the trunk mesh (mesh bounding box x +-0.645, y +-0.298).
    - {type: box, size: [1.0, 0.5, 0.2], pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]},
       color: [0.25, 0.27, 0.30, 1.0]}
# Pose of the arm base frame A in B (X_BA): front of the trunk, on its top face (z = +0.1),
# A axes parallel to B. The exact mounting point is our choice; it is inside the box outline.
arm_mount: {xyz: [0.40, 0.0, 0.10], rpy: [0, 0, 0]}
# Height of B above flat ground in the home posture (reference "derived" value).
nominal_height: 0.596
