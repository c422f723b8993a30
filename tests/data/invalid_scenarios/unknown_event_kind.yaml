# expect: events[0].kind: unknown event kind 'teleport'
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
events: [{kind: teleport, time_s: 1}]
