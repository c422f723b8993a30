# expect: slam: must be a map of SLAM settings
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
slam: 30
