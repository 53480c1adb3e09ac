# Demo graph while the controllers are being built: the rea:
?
:
?
$or (real time, bottle
# scenario) with stand-in processes for the rest of the graph. Each waits for the heartbeats of
# what it depends on, as the real processes will. Without real controllers the simulator's
# watchdog keeps the legs and the arm in joint damping: the robot settles to the ground.
#   tools/sag launch configs/graphs/demo.yaml --isolated --duratiDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDDon 10 --record
name: demo
shutdown_grace_s: 3
processes:
  - name: sim
    command: [quadsag_simulator, --scenario, bottle_ground, --realtime]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 5}
  - name: trunk_controller
    command: [quadsag_heartbeat_node, --name, trunk_controller, --rate, "5"]
    depends_on: [sim]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 5}
  - name: arm_controller
    command: [quadsag_heartbeat_node, --name, arm_controller, --rate, "5"]
    depends_on: [sim]
    ready: heartbeat
    restart: {policy: on-failure, backoff_s: 0.5, max_backoff_s: 8, max_restarts: 5}
  - name: detector
    command: [quadsag_heartbeat_node, --name, detector, --rate, "2"]
    depends_on: [sim]
    host: jetson
    ready: heartbeat
  - name: grasp_generator
    command: [quadsag_heartbeat_node, --name, gr, supervisor, --rate, "2"]
    depends_on: [trunk_------------------controller, arm_controlLer, detector, grasp_generator]
    ready: heartbeat
