# Two-finger parallel-jaw gripper (Robotiq 2F-85 class). Source: ros_kortex
# kortex_description/grippers/robotiq_2f_85 (BSD-3); the stroke is in the product name.
# Everything is expressed in the arm's end-effector frame EE (z out of the flange).
# The fingers open and close along opening_axis; the camera sits at +y of EE (camera.yaml).
# Inertia: a solid box 0.085 x 0.065 x 0.14 m of the whole mass (our approximation).
inertial:
  mass: 0.925      # the URDF lists 0.364 kg; the real unit weighs about 0.9 kg
  com: [0, 0, 0.055]
  inertia: {ixx: 0.0018365, iyy: 0.0020677, izz: 0.0008826, ixy: 0, ixz: 0, iyz: 0}
tool_centre_offset: [0, 0, 0.120]   # tool centre point (between the finger pads) in EE
stroke: 0.085                       # max opening between the finger pads
opening_axis: [1, 0, 0]
grip_force: {min: 20.0, max: 235.0} # N (vendor figure)
finger_mass: 0.05                   # each finger, included in inertial.mass
# Finger: a box, length along EE z, width along EE y, depth along the opening axis.
finger: {length: 0.06, width: 0.022, depth: 0.012, base_z: 0.08}
finger_pad: {length: 0.038, width: 0.022}   # centred on the tool centre along z
palm:
  size: [0.085, 0.065, 0.08]       # along EE x, y, z; from the flange to the finger bases
  shapes:
    - {type: box, size: [0.085, 0.065, 0.08], pose: {xyz: [0, 0, 0.04], rpy: [0, 0, 0]},
       color: [0.15, 0.15, 0.15, 1.0]}
finger_color: [0.20, 0.20, 0.22, 1.0]
