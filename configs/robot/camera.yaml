# Wrist colour-depth camera (Kinova Gen3 vision module). Source: ros_kortex kortex_description
# (BSD-3) and the vendor's default calibration, via robot_facts.yaml.
#
# Poses are in the arm's end-effector frame EE. The vendor frames have rpy (pi, pi, 0), i.e.
# Rz(pi) of EE: their z is EE z (the viewing direction, out of the flange), x = -x_EE,
# y = -y_EE. The camera sits at +y of EE, so -y_EE points from the camera towards the tool:
# down in the image. That frame therefore already is the optical frame (z forward, x right,
# y down), and we use it as such.
parent: end_effector
optical_frame: {xyz: [0, 0.05639, -0.00305], rpy: [3.141592653589793, 3.141592653589793, 0]}
depth_optical_frame: {xyz: [0.0275, 0.066, -0.00305], rpy: [3.141592653589793, 3.141592653589793, 0]}
# Pinhole intrinsics (pixels, zero distortion) per supported resolution of the colour image.
# The simulator renders depth registered to the colour image, so the same intrinsics apply to
# the registered depth image. 424x240 is the depth sensor's mode: colour is rendered at that
# resolution with the depth intrinsics (depth registered to colour).
modes:
  - {width: 424, height: 240, fx: 314.625, fy: 314.625, cx: 212.26, cy: 120.86}
  - {width: 480, height: 270, fx: 360.013, fy: 360.013, cx: 243.87, cy: 137.92}
  - {width: 640, height: 480, fx: 653.68, fy: 651.86, cx: 311.75, cy: 232.40}
  - {width: 1280, height: 720, fx: 1297.67, fy: 1298.63, cx: 620.91, cy: 238.28}
default_mode: {width: 424, height: 240}
fps: [15, 30]
depth_range: {min: 0.18, max: 5.0}   # m; the minimum is a guess for this sensor class
depth_scale: 0.001                    # uint16 depth unit: millimetres
stereo_baseline: 0.05524
shapes:   # housing, in EE (also part of the bracelet link's shapes for collisions)
  - {type: box, size: [0.09, 0.025, 0.02], pose: {xyz: [0, 0.0564, 0.003], rpy: [0, 0, 0]},
     color: [0.10, 0.10, 0.12, 1.0], collision: false}
