# expect: speeed: unknown key
# line: 4
world: ../../../worlds/tiny_room.yaml
speeed: 3
commands: [{v: 0.5, duration_s: 1}]
