world: ../../../../worlds/tiny_room.yaml
start: [1, 1, 0]
commands: [{v: 1e308, duration_s: 1}]
