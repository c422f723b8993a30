world: ../../../../worlds/tiny_room.yaml
robot:
	radius_m: 0.3
