# expect: route.stuck_timeout_s: -1 is outside the allowed range [0, 1e+05] s
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [2, 1]], stuck_timeout_s: -1}
