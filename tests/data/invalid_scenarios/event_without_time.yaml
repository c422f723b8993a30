# expect: events[0].time_s: is required
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
events: [{kind: bump}]
