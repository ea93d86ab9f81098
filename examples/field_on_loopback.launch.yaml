# The field setup of the paper (Fig. 5) on one machine, as three processes that find each other over DDS on
# loopback only (127.0.0.1, interface lo): the robot (the experiment's controller, graphs/deploy/robot.yaml), the
# operator station (scripted operator and force-feedback stick model, graphs/deploy/operator.yaml) and the
# simulated Husky (plant, RTK GNSS, IMU, obstacles, graphs/deploy/sim_robot.yaml).
#   trellis launch examples/field_on_loopback.launch.yaml [--duration 120]    (Ctrl-C stops it)
# or examples/field_on_loopback.sh. docs/deploy.md explains every file.
name: field_on_loopback
domain_id: 42                # exported to the processes as TRELLIS_DDS_DOMAIN (and ROS_DOMAIN_ID)
network: loopback            # CYCLONEDDS_URI = a loopback-only configuration with the discovery tag
discovery_tag: auto          # $TRELLIS_DDS_TAG, else a new one: runs of other users never see this one
output: out/field_on_loopback
stop_timeout: 5
duration: 0                  # until Ctrl-C (or --duration S)
processes:
  - {name: sim_robot, graph: ../graphs/deploy/sim_robot.yaml}
  - {name: robot, graph: ../graphs/deploy/robot.yaml, on_exit: stop_all}
  - {name: operator, graph: ../graphs/deploy/operator.yaml}
