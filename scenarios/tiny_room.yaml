# A few seconds in a small room, for fast tests.
name: tiny_room
world: ../worlds/tiny_room.yaml
seed: 7
start: [1.0, 1.0, 0]
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.005, right_radius_error: -0.003,
           wheel_base_error: 0.01, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
commands:
  - {v: 0.5, w: 0.0, duration_s: 4}
  - {v: 0.2, w: 0.8, duration_s: 2}
  - {v: 0.4, w: 0.0, duration_s: 2}
slam: {filter: {particles: 20, samples: 200}}
expect: {ate_rmse_m: 0.05, map_f1: 0.8}
