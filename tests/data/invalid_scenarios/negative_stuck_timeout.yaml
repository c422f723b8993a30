# expect: route.stuck_timeout_s: must not be negative
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [2, 1]], stuck_timeout_s: -1}
