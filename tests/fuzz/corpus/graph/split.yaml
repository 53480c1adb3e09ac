# The SAG graph on two machines: perception (detector, grasp generator) on host "jetson",
# control (trunk and arm controllers, supervisor) and the simulator on host "robot".
#   robot:   tools/sag launch split --host robot --record
#   jetson:  tools/sag launch split --host jetson
# Each side waits for the other side's processes through their heartbeats. The two machines must
# share one LCM network: lcm_url uses ttl=1 (set the group to your network's); the default ttl=0
# would keep the traffic on each host. With no --host everything runs on one machine (what
# `tools/sag run --graph configs/graphs/split.yaml` does, in a private namespace with ttl=0).
name: split
lcm_url: "udpm://239.255.76.67:7667?ttl=1&recv_buf_size=4194304"
shutdown_grace_s: 3
processes:
  - name: sim
    host: robot
    command: [quadsag_simulator, --scenario, bottle_ground, --lockstep]
    ready: heartbeat
    ready_timeout_s: 30
  - name: trunk_controller
    host: robot
    command: [quadsag_trunk_controller]
    depends_on: [sim]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: arm_controller
    host: robot
    command: [quadsag_arm_controller]
    depends_on: [sim]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: detector
    host: jetson
    command: [quadsag_detector]
    depends_on: [sim]
    ready: heartbeat
    ready_timeout_s: 30
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: grasp_generator
    host: jetson
    command: [quadsag_grasp_generator]
    depends_on: [sim]
    ready: heartbeat
    ready_timeout_s: 30
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 3}
  - name: supervisor
    host: robot
    command: [quadsag_supervisor, --target, bottle]
    depends_on: [trunk_controller, arm_controller, detector, grasp_generator]
    ready: heartbeat
