# expect: route.waypoints: the robot (radius 0.30 m) at (3.500000, 2.800000) overlaps a box
world: ../../../worlds/tiny_room.yaml
route: {waypoints: [[3.5, 2.8], [1, 1]]}
