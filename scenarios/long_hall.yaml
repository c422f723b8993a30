# One lap of about 200 m round the long hall with poor odometry: drift grows to metres before
# the loop closes.
name: long_hall
world: ../worlds/long_hall.yaml
seed: 21
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.004, right_radius_error: -0.002,
           wheel_base_error: 0.02, ticks_per_rev: 4096, noise: 0.01}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
route:
  waypoints: [[8, 7], [72, 7], [72, 43], [8, 43]]
  laps: 1
  speed_mps: 0.5
slam: {filter: {particles: 30, samples: 300}}
expect: {ate_rmse_m: 0.30, loop_closure_error_max_m: 0.30, map_f1: 0.80, map_ghost_share: 0.05}
