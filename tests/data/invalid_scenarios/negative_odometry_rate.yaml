# expect: odometry.rate_hz: must be greater than 0
world: ../../../worlds/tiny_room.yaml
odometry: {rate_hz: -20}
commands: [{v: 0.5, duration_s: 1}]
