# expect: route.waypoints: needs at least 2 points
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1]]}
