world: ../../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1], [1e308, 1]]}
