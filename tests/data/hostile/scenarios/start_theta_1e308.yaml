world: ../../../../worlds/tiny_room.yaml
commands: [{v: 0.3, w: 0.0, duration_s: 1}]
start: [1, 1, 1e308]
