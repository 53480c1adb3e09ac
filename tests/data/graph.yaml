# The graph the golden logs beside it were recorded with (configs/graphs/sim.yaml, copied by
# tests/replay/record_golden.sh): `quadsag_replay replay` takes each node's options from it.
name: sim
shutdown_grace_s: 3
processes:
  - name: sim
    command: [quadsag_simulator, --scenario, bottle_ground, --lockstep]
    ready: heartbeat
    ready_timeout_s: 30
  - name: trunk_controller
    command: [quadsag_trunk_controller]
    depends_on: [sim]
    ready: heartbeat
    heartbeat_timeout_s: 1.5
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: arm_controller
    command: [quadsag_arm_controller]
    depends_on: [sim]
    ready: heartbeat
    heartbeat_timeout_s: 1.5
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: detector
    command: [quadsag_detector]
    depends_on: [sim]
    ready: heartbeat
    heartbeat_timeout_s: 3
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: grasp_generator
    command: [quadsag_grasp_generator]
    depends_on: [sim]
    ready: heartbeat
    heartbeat_timeout_s: 5
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: supervisor
    command: [quadsag_supervisor, --target, bottle]
    depends_on: [trunk_controller, arm_controller, detector, grasp_generator]
    ready: heartbeat
    # Restarted, it starts the mission over from a fresh search. Its heartbeat follows
    # ROBOT_STATE, which pauses while the lockstep simulator waits out a silent participant.
    heartbeat_timeout_s: 3
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
