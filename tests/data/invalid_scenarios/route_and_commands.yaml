# expect: commands: give either route or commands, not both
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [3, 1]]}
commands: [{v: 0.5, duration_s: 1}]
