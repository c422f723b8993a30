# expect: route: needs a route, commands, or a duration_s
world: ../../../worlds/tiny_room.yaml
