# expect: world: world file
world: ../no_such_world.yaml
commands: [{v: 0.5, duration_s: 1}]
