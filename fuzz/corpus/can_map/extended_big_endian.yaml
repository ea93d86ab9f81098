description: extended ids, big endian, flags
receive:
  - name: status
    id: 0x18FF1234
    extended: true
    signals:
      pitch: {byte: 0, size: 4, endian: big, signed: true, scale: 4.656612875245797e-10}
      roll: {byte: 4, size: 2, endian: big, signed: false, scale: 3.0518509475997192e-05, offset: -1.0}
      deadman: {byte: 6, bit: 0}
      estop: {byte: 6, bit: 1}
send:
  - name: command
    id: 0x18FF4321
    extended: true
    dlc: 6
    signals:
      pitch_target: {byte: 0, size: 2, endian: big, scale: 3.0518509475997192e-05}
      enable: {byte: 2, bit: 0}
      counter: {byte: 3, size: 1, signed: false}
    constants:
      - {byte: 4, size: 2, value: 4660}
