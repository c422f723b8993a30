# expect: odometry.rate_hz: -20 is outside the allowed range (0, 200] Hz
world: ../../../worlds/tiny_room.yaml
odometry: {rate_hz: -20}
commands: [{v: 0.5, duration_s: 1}]
