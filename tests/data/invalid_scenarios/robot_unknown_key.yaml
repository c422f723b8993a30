# expect: robot.wheelbase: unknown key
world: ../../../worlds/tiny_room.yaml
robot: {wheelbase: 0.5}
commands: [{v: 0.5, duration_s: 1}]
