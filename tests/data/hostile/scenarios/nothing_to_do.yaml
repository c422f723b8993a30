world: ../../../../worlds/tiny_room.yaml
start: [1, 1, 0]
