# expect: laser.beams: 1 is outside the allowed range [2, 10000] beams
# line: 4
world: ../../../worlds/tiny_room.yaml
laser: {beams: 1}
commands: [{v: 0.5, duration_s: 1}]
