# The SAG graph on the real robot: the hardware driver in place of the simulator, perception on
# the Jetson, control on the robot PC. Paths are relative to the repository root.
#   robot PC:  tools/sag launch robot --host robot-pc --record
#   Jetson:    tools/sag launch robot --host jetson
# Both machines must share one LCM network: set lcm_url (or LCM_DEFAULT_URL) to a multicast
# group with ttl=1 on the robot's wired network, never the default ttl=0 (loopback only).
# Before the first run, check the driver: tools/sag driver-check (sim/DRIVER_CONTRACT.md).
name: robot
lcm_url: "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304"
shutdown_grace_s: 3
processes:
  # The hardware driver: implements sim/DRIVER_CONTRACT.md (ROBOT_STATE 1 kHz, CAMERA 15/30 Hz,
  # HEARTBEAT; takes LEG_COMMAND/ARM_COMMAND; 50 ms watchdog to damping). Not part of this
  # project: replace the command with the robot's driver. It must publish HEARTBEAT as
  # process "driver". The controllers need no other change.
  - name: driver
    host: robot-pc
    command: [hyq_lcm_driver]         # the vendor driver, on PATH
    ready: heartbeat
    ready_timeout_s: 30
    restart: {policy: never}   # a driver that dies leaves the robot to its own fail-safe
  - name: trunk_controller
    host: robot-pc
    command: [quadsag_trunk_controller]
    depends_on: [driver]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: arm_controller
    host: robot-pc
    command: [quadsag_arm_controller]
    depends_on: [driver]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: detector
    host: jetson
    command: [quadsag_detector]
    depends_on: [driver]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: grasp_generator
    host: jetson
    command: [quadsag_grasp_generator]
    depends_on: [driver]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: supervisor
    host: robot-pc
    command: [quadsag_supervisor, --target, bottle]
    depends_on: [trunk_controller, arm_controller, detector, grasp_generator]
    ready: heartbeat
