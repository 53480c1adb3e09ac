# Grasp-pose generator (procs/grasp_generator, libs/grasping). Lengths in metres.
# The gripper geometry (stroke, fingers, palm, tool centre point) comes from the robot
# description, not from here.
robot_description: ../robot/robot.yaml   # relative to this file
frame_ring_size: 8          # recent CAMERA frames kept for requests naming a frame_utime
max_frame_age_s: 2.0        # robot clock; an older "latest" frame is refused
heartbeat_hz: 2.0

generator:
  # Model-based grasps for classes of known shape: the shape is fitted to the view (a sphere,
  # a standing or lying cylinder, a box on a face) and grasps are placed on the whole of it,
  # checked along their path from the pre-grasp; they rank above the view-only candidates.
  shapes:
    class_shapes: {ball: sphere, bottle: cylinder, box: box}
    max_rms: 0.006          # fit residual above which the fit is refused
    min_size: 0.01          # radius / half extent accepted
    max_size: 0.20
    support_layer: 0.02     # two upward layers this far apart: the lower is a table top
    grip_depth: 0.03        # top-down grasps: tool centre this far below the top face
    side_height: 0.6        # side grasps of a standing cylinder, fraction of its height
    tip_clearance: 0.012    # finger tips above the support
    path_clearance: 0.008   # the hand's path clears the shape by this (less for tight fits)
    width_clearance: 0.0025 # each side between the shape and the open fingers
    yaw_steps: 3            # approach azimuths within +-max_yaw_offset_deg of the line of sight
    max_yaw_offset_deg: 35
    tilt_steps: 3           # from vertical (top-down) up to max_tilt_deg towards the robot
    max_tilt_deg: 40
  crop:
    core_fraction: 0.5      # robust target depth: median over the central 50 % of the box
    band_front: 0.10        # kept in front of the robust depth
    band_back: 0.15         # kept behind it (a grasped object is at most a stroke deep)
    obstacle_margin_px: 30  # the box grown by this is searched for obstacles
    box_tolerance_px: 4     # band points this close outside the box are neither (cut silhouette)
    obstacle_reach: 0.25    # obstacle points farther than this outside the band are ignored
    min_object_points: 30
  ground:
    enabled: true
    height: 0.0             # ground plane z in the world
    point_margin: 0.01      # points lower than this above it are ground, not object
    hand_margin: 0.005      # no finger or palm corner lower than this above it
  filter:
    voxel_size: 0.004       # a pixel is about 2 mm at 0.6 m
    obstacle_voxel_size: 0.008
    outlier_method: statistical   # none | statistical | radius
    statistical_neighbours: 12
    statistical_std_ratio: 2.0
    radius: 0.012
    radius_min_neighbours: 4
  normals:
    radius: 0.012
    frame_radius: 0.02      # neighbourhood of the local frames (curvature axis)
    threads: 2
  candidates:
    num_samples: 60
    seed: 1
    normal_rotations: 5     # approach against the normal, turned about the curvature axis
    max_normal_rotation_deg: 60
    face_approaches: 7      # closing along the normal, approaches around it
    max_face_approach_deg: 90
    slide_min: -0.08        # hand slides along its approach, relative to the sample point
    slide_max: 0.04
    slide_step: 0.01
  checks:
    min_points_between: 10
    palm_clearance: 0.005
    width_clearance: 0.005
    friction_coefficient: 0.8   # rubber pads; silhouette normals lean ~25 deg to the camera
    contact_band: 0.004
    min_contact_fraction: 0.25
    occluded_side_quality: 0.8   # one contact seen, one assumed on a surface facing away
    min_edge_facing: 0.25        # ... if the visible surface ends at an edge, not a silhouette
    max_approach_up: 0.3    # unit approach z at most this: never from below
    min_approach_away: -0.2 # horizontal approach . (robot -> object) at least this
    refuse_wide_silhouette: true  # narrowest visible extent > stroke + margin: refused
    wide_silhouette_margin: 0.02  # a box seen across its diagonal looks wider than it is
  output:
    max_grasps: 5
    pregrasp_distance: 0.10
    nms_distance: 0.01
    nms_angle_deg: 20
    refine: true
    refine_count: 5
    refine_iterations: 20
