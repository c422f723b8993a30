world: ../worlds/start_outside.yaml
start: [50, 50, 0]
commands: [{v: 0.3, w: 0.0, duration_s: 1}]
