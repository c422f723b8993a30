world: ../../../../worlds/tiny_room.yaml
start: [1, 1, 0]
commands: [{v: 0, duration_s: 60000}, {v: 0, duration_s: 60000}]
