# expect: seed: must be a non-negative integer
world: ../../../worlds/tiny_room.yaml
seed: -4
commands: [{v: 0.5, duration_s: 1}]
