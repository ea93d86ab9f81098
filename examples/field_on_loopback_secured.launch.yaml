# examples/field_on_loopback.launch.yaml with DDS Security (docs/security.md): every process authenticates with its
# own identity from the project CA, may publish and subscribe only what its permissions grant (only the operator
# station writes rt/joy, only the robot writes rt/cmd_vel), and the command topics are encrypted. Make the keys
# first, next to the checkout (never inside it), then launch:
#   scripts/make-security.sh ../trellis-keys
#   trellis launch examples/field_on_loopback_secured.launch.yaml [--duration 120]
name: field_on_loopback_secured
domain_id: 42
network: loopback
discovery_tag: auto
output: out/field_on_loopback_secured
stop_timeout: 5
duration: 0
security:                    # shared by every process; paths relative to this file
  identity_ca: ../../trellis-keys/public/ca.cert.pem
  permissions_ca: ../../trellis-keys/public/ca.cert.pem
  governance: ../../trellis-keys/enclaves/governance.p7s
processes:                   # each process's own identity: an enclave folder of the keystore
  - {name: sim_robot, graph: ../graphs/deploy/sim_robot.yaml, security: {enclave: ../../trellis-keys/enclaves/base}}
  - {name: robot, graph: ../graphs/deploy/robot.yaml, on_exit: stop_all,
     security: {enclave: ../../trellis-keys/enclaves/robot}}
  - {name: operator, graph: ../graphs/deploy/operator.yaml, security: {enclave: ../../trellis-keys/enclaves/operator}}
