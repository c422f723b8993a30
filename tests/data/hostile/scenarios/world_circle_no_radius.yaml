world: ../worlds/circle_no_radius.yaml
start: [1.0, 1.0, 0]
commands: [{v: 0.3, w: 0.0, duration_s: 1}]
