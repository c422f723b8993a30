# One loop lap with corrupted scans (a share of the beams replaced by random ranges).
name: stress_corrupted_scan
seed: 74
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
  - {kind: corrupted_scan, time_s: 10, magnitude: 1.0}
  - {kind: corrupted_scan, time_s: 40, magnitude: 0.5}
event_rates: {corrupted_scan_per_m: 0.05}
slam: {filter: {particles: 30, samples: 300}}
expect: {ate_rmse_m: 0.10, loop_closure_error_max_m: 0.10, map_f1: 0.85, map_ghost_share: 0.02}
