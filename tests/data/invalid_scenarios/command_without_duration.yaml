# expect: commands[0].duration_s: is required
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5}]
