# expect: robot.laser_offset_m: must be less than robot.radius_m
# line: 4
world: ../../../worlds/tiny_room.yaml
robot: {radius_m: 0.2, laser_offset_m: 0.3}
commands: [{v: 0.5, duration_s: 1}]
