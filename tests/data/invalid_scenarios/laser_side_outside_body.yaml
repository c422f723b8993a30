# expect: robot.laser_offset_y_m: must be less than robot.radius_m
world: ../../../worlds/tiny_room.yaml
robot: {radius_m: 0.2, laser_offset_m: 0.1, laser_offset_y_m: 0.18}
commands: [{v: 0.1, duration_s: 1}]
