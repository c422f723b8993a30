world: ../../../../worlds/tiny_room.yaml
route: {waypoints: [[1, 1]]}
