# expect: events[0].wheel: must be 'left' or 'right', not 'middle'
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
events: [{kind: wheel_slip, time_s: 0.5, wheel: middle}]
