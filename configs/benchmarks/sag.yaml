# The standard benchmark of the SAG mission (issue 15): where, what and how the robot is asked
# to grasp, drawn at random per run. Schema: sim/scenario/include/quadsag/scenario/benchmark.hpp
# and distribution.hpp. Run: tools/sag batch --benchmark configs/benchmarks/sag.yaml --count 200
#
# Bearings and distances are in the robot's frame (bearing 0 front, +1.57 left, -1.57 right,
# 3.14 behind; distance from the base centre to the object's centre). The robot starts at the
# origin with any yaw. Durations are short: a failure runs to its duration, and a batch of 200
# must fit in about an hour on 2 cores (the suite's median time to grasp is about 20 s).
name: sag
objects:
  bottle:   # red: the detector's 'bottle' profile (hue [170, 10]) holds every colour below
    shape: cylinder
    size: {radius: [0.028, 0.04], length: [0.16, 0.26]}
    mass: [0.2, 0.6]
    friction: [0.6, 1.0]
    color: [[170, 15, 15], [230, 45, 45]]
  box:      # blue ('box', hue [103, 127]); closing width min(x, y) <= 0.07 m
    shape: box
    size: {x: [0.04, 0.07], y: [0.05, 0.08], z: [0.08, 0.16]}
    mass: [0.1, 0.4]
    friction: [0.6, 1.0]
    color: [[20, 45, 170], [45, 80, 230]]
  ball:     # green ('ball', hue [52, 78])
    shape: sphere
    size: {radius: [0.03, 0.04]}
    mass: [0.05, 0.2]
    friction: [0.6, 1.0]
    color: [[25, 150, 40], [55, 210, 75]]
categories:
  # One class each, on the ground in front.
  - name: front_bottle
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.4]}
  - name: front_box
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {box: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.4]}
  - name: front_ball
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {ball: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.4]}
  # Any class, to the sides and behind.
  - name: left
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [1.2, 1.95], distance: [1.4, 2.4]}
  - name: right
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-1.95, -1.2], distance: [1.4, 2.4]}
  - name: behind
    share: 0.08
    duration: 70
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [2.6, 3.68], distance: [1.4, 2.4]}
  # Near (under 1.2 m from the base) and far (2.5-3.5 m), in front.
  - name: near
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-0.6, 0.6], distance: [0.8, 1.2]}
  - name: far
    share: 0.08
    duration: 90
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-0.5, 0.5], distance: [2.5, 3.5]}
  # On a table facing the robot, near its edge on the robot's side.
  - name: table
    share: 0.10
    duration: 70
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-0.5, 0.5], distance: [1.5, 2.2]}
    table: {height: [0.38, 0.50], depth: [0.5, 0.8], width: [0.5, 0.9],
            edge_distance: [0.08, 0.2]}
  # Two objects of the target's class: the nearer one is the target (SIM_TRUTH judges it).
  - name: same_pair
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.2]}
    distractors: {same_class: [1, 1], bearing: [-0.8, 0.8], distance: [2.2, 3.5],
                  min_spacing: 0.3, farther_by: 0.6}
  # One to three objects of the other classes around.
  - name: other_distractors
    share: 0.08
    duration: 60
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1, ball: 1}, bearing: [-0.5, 0.5], distance: [1.4, 2.4]}
    distractors: {other_class: [1, 3], bearing: [-1.2, 1.2], distance: [1.0, 3.5],
                  min_spacing: 0.3}
  # The target slides on the ground: before the grasp phase (while the robot searches and
  # walks) and during it (from about when the robot arrives, 8-14 s in the suite). Bottles and
  # boxes only: the simulator carries the object during a segment (its velocity set, translation
  # only, sliding without friction) and lets go after it, so a ball would roll on; friction stops
  # a bottle or a box at once, upright.
  - name: moving_before
    share: 0.05
    duration: 70
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1}, bearing: [-0.5, 0.5], distance: [1.5, 2.4]}
    moving: {share: 1.0, start: [1, 5], speed: [0.05, 0.2], for: [2, 6]}
  - name: moving_during
    share: 0.05
    duration: 70
    robot: {yaw: [-3.14159, 3.14159]}
    target: {classes: {bottle: 1, box: 1}, bearing: [-0.5, 0.5], distance: [1.5, 2.4]}
    moving: {share: 1.0, start: [8, 14], speed: [0.05, 0.2], for: [1.5, 4]}
