# expect: expect.ate_rmse_m: must be a number, not 'small'
world: ../../../worlds/tiny_room.yaml
commands: [{v: 0.5, duration_s: 1}]
expect: {ate_rmse_m: small}
