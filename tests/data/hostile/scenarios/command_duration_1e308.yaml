world: ../../../../worlds/tiny_room.yaml
start: [1, 1, 0]
commands: [{v: 0.3, duration_s: 1e308}]
