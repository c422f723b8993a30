# expect: start: the robot (radius 0.30 m) at (0.100000, 2.000000) overlaps a wall
# line: 4
world: ../../../worlds/tiny_room.yaml
start: [0.1, 2.0, 0]
commands: [{v: 0.5, duration_s: 1}]
