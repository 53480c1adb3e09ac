# Simulator settings (quadsag_sim --config). Physics values follow the ODE settings seen for
# legged robots (see shared reference notes): 1 ms step, quick-step solver, stiff foot contacts.
mode: lockstep            # lockstep | realtime (--realtime / --lockstep override)
world:
  step: 0.001                   # s; the 1 kHz low-level joint loop runs once per step
  solver_iterations: 50         # quick-step iterations; 20 is faster but softer
  sor: 1.3
  erp: 0.2
  cfm: 1.0e-9
  contact_surface_layer: 0.001  # m of allowed penetration, stops contact jitter
  contact_max_correcting_vel: 100
  contact_kp: 1.0e6             # N/m; below ~1.5e5 standing feet drift
  contact_kd: 100               # N s/m  -> ERP 0.91, CFM 9.1e-4 at 1 ms
  ground_friction: 0.8
  foot_friction: 1.0
  finger_friction: 1.0
  robot_friction: 0.5
  object_rolling_resistance: 0.002  # m; a 3.5 cm ball kicked to 0.3 m/s rolls 5.8 cm and stops (world_test)
  max_contacts_per_pair: 4
  watchdog_timeout: 0.05        # s without a fresh command -> that subsystem goes to damping
  leg_damping_kd: 20
  arm_damping_kd: 4
  gripper_speed: 0.15           # m/s per finger (faster than a 2F-85's 150 mm/s closing: slower closing rolls balls away; see the notes)
  gripper_open_force: 60        # N
  fallen_height: 0.25
  fallen_tilt: 1.0
camera:
  enabled: true
  fps: 15
  width: 424
  height: 240
  color_encoding: jpeg  # on the wire: raw | jpeg (jpeg_quality); sim/DRIVER_CONTRACT.md "Camera"
  jpeg_quality: 90
  depth_encoding: png   # raw | png (lossless 16-bit)
truth_rate_hz: 100
heartbeat_rate_hz: 2
lockstep_timeout_s: 0.25
lockstep_start_timeout_s: 30
lockstep_drop_after: 5
# Processes the simulator waits for in lockstep (matched by their HEARTBEAT name). A participant
# that never shows up is not waited for; one that stops answering is dropped after
# lockstep_drop_after timeouts and waited for again once heard.
participants:
  - {name: trunk_controller, channel: LEG_COMMAND, period_ms: 4}
  - {name: arm_controller, channel: ARM_COMMAND, period_ms: 1}
  - {name: supervisor, channel: SAG_COMMAND, period_ms: 20}
  - {name: detector, channel: DETECTIONS, on: frame}
  - {name: grasp_generator, channel: GRASP_CANDIDATES, on: request}
