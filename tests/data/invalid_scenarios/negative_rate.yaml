# expect: event_rates.bump_per_m: -0.1 is outside the allowed range [0, 100] per m
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
event_rates: {bump_per_m: -0.1}
