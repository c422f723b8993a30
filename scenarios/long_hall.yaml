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
# slam.motion: `dpslam fit-motion` on `dpslam simulate scenarios/long_hall.yaml --sim-seed 1001`
# with --inflate 2; laser_x_m: the robot's laser_offset_m; sigma_m 0.05 m: the simulated
# laser's 0.015 m noise plus a cell of quantisation (scenarios/README.md).
slam:
  laser: {laser_x_m: 0.25, sigma_m: 0.05}
  motion: {mean_c_d: 1.3702e-05, mean_c_t: -0.00058464, mean_d_d: 1.0005,
           mean_d_t: -0.23243, mean_t_d: -0.00027231, mean_t_t: 0.85033,
           sigma_c_d: 0, sigma_c_t: 0.2458, sigma_d_d: 0.00099405,
           sigma_d_t: 0, sigma_t_d: 0.0034652, sigma_t_t: 0.37244,
           min_sigma_c_cells: 0.1, min_sigma_d_cells: 0.15347, min_sigma_t_rad: 0.002}
  filter: {particles: 30, samples: 300}
# Bounds: the goals of issue 10 (the flat and the hierarchical filter both miss them; label slow,
# scenarios/README.md), the loop-closure error held to the ATE goal, the ratio by the rule.
expect: {ate_rmse_m: 0.10, loop_closure_error_max_m: 0.10, map_f1: 0.90,
         map_ghost_share: 0.01, ate_ratio_to_odometry: 0.023}
