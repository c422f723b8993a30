world: ../worlds/image_start_in_wall.yaml
start: [0.02, 2.0, 0]
commands: [{v: 0.3, w: 0.0, duration_s: 1}]
