# expect: laser.beams: must be at least 2
# line: 4
world: ../../../worlds/tiny_room.yaml
laser: {beams: 1}
commands: [{v: 0.5, duration_s: 1}]
