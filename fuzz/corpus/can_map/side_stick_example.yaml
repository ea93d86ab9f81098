# Message map of a two-axis force-feedback side stick for drivers.can_side_stick (format: docs/deploy.md,
# "Hardware drivers").
#
# THIS IS AN EXAMPLE LAYOUT, not a vendor's protocol: the ids, offsets and scaling below are placeholders in the
# shape such sticks use (one status frame and one command frame per axis, 16-bit positions with full deflection at
# +-32767). Copy the real ones from your stick's CAN documentation (for the Brunner CLS-P: the interface
# description of its CAN gateway / drives) before connecting it, and check the directions with
# `candump can0` while moving the stick: pitch must read +1 fully forward, roll +1 fully to the LEFT (r > 0 turns
# the robot left); a negative scale flips a direction.
description: example two-axis force-feedback side stick (placeholder layout)
bitrate: 500000                # what `ip link set can0 type can bitrate ...` must match (documentation only)
receive:                       # frames the stick sends; every one must keep arriving within the block's deadline
  - name: pitch_status
    id: 0x181
    min_dlc: 4                 # shorter frames are rejected as truncated
    signals:
      pitch: {byte: 0, size: 2, endian: little, signed: true, scale: 3.0518509475997192e-05}   # 1 / 32767
      fault: {byte: 2, bit: 7}                                                                  # drive fault flag
      # deadman: {byte: 2, bit: 0}   # a grip button that must be held for the stick to count (optional)
      # estop: {byte: 2, bit: 1}     # a button that requests a stop (optional)
  - name: roll_status
    id: 0x182
    min_dlc: 4
    signals:
      roll: {byte: 0, size: 2, endian: little, signed: true, scale: -3.0518509475997192e-05}   # device +right
send:                          # frames sent to the stick at every hit (or every send_period)
  - name: pitch_command
    id: 0x201
    dlc: 8
    signals:
      pitch_target: {byte: 0, size: 2, endian: little, signed: true, scale: 3.0518509475997192e-05}
      pitch_stiffness: {byte: 2, size: 2, endian: little, signed: false, scale: 1.0}
      enable: {byte: 4, bit: 0}
      counter: {byte: 5, size: 1, signed: false}
    constants:
      - {byte: 7, size: 1, value: 0x01}   # e.g. an "autopilot" mode byte
  - name: roll_command
    id: 0x202
    dlc: 8
    signals:
      roll_target: {byte: 0, size: 2, endian: little, signed: true, scale: -3.0518509475997192e-05}
      roll_stiffness: {byte: 2, size: 2, endian: little, signed: false, scale: 1.0}
      enable: {byte: 4, bit: 0}
    constants:
      - {byte: 7, size: 1, value: 0x01}
