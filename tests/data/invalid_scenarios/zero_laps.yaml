# expect: route.laps: 0 is outside the allowed range [1, 10000] laps
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [3, 1]], laps: 0}
