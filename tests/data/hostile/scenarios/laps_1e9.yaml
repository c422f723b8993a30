world: ../../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [3, 1]], laps: 1000000000}
