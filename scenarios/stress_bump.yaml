# One loop lap with bumps that shift and turn the robot unseen by the encoders.
name: stress_bump
seed: 72
world: ../worlds/loop_corridor.yaml
route:
  waypoints: [[1, 1], [15, 1], [15, 13], [1, 13]]
  laps: 1
  speed_mps: 0.5
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.002, right_radius_error: -0.001,
           wheel_base_error: 0.01, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
events:
  - {kind: bump, time_s: 20, magnitude: 0.15, direction_deg: 90, turn_deg: 8}
  - {kind: bump, time_s: 60, magnitude: 0.2, direction_deg: -120, turn_deg: -5}
event_rates: {bump_per_m: 0.02}
slam: {filter: {particles: 30, samples: 300}}
expect: {ate_rmse_m: 0.10, loop_closure_error_max_m: 0.10, map_f1: 0.85, map_ghost_share: 0.02}
