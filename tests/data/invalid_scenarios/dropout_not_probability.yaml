# expect: laser.dropout_rate: must be between 0 and 1
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
laser: {dropout_rate: 1.5}
