# expect: world: is required
commands: [{v: 0.5, duration_s: 1}]
