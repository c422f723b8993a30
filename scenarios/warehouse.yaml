# Four and a half passes along the aisles of the 40 m x 30 m rack warehouse (about 180 m at
# 0.5 m/s, about 1,840 scans), ending in the last aisle: the memory and speed case of issue 12 (a
# 2,000-scan run in rack aisles took 1.76 GB and 237 ms a scan at P = 30). Long: label slow.
name: warehouse
world: ../worlds/warehouse.yaml
seed: 12
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.002, right_radius_error: -0.001,
           wheel_base_error: 0.01, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
route:
  waypoints: [[2, 2], [38, 2], [38, 5.75], [2, 5.75], [2, 9.25], [38, 9.25], [38, 12.75],
              [2, 12.75], [2, 16.25], [26, 16.25]]
  closed: false  # ends in the last aisle: the leg back to the start would cross the racks
  speed_mps: 0.5
# slam.motion: `dpslam fit-motion` on `dpslam simulate scenarios/loop_5laps.yaml --seed 1001`
# with --inflate 2 (the same robot); laser_x_m: the robot's laser_offset_m; sigma_m 0.05 m:
# the simulated laser's 0.015 m noise plus a cell of quantisation (scenarios/README.md).
slam:
  laser: {laser_x_m: 0.25, sigma_m: 0.05}
  motion: {mean_c_d: 7.7761e-08, mean_c_t: -0.0010467, mean_d_d: 1.0003,
           mean_d_t: -0.018836, mean_t_d: -0.00016265, mean_t_t: 0.98497,
           sigma_c_d: 6.2437e-05, sigma_c_t: 0.26734, sigma_d_d: 0.0064406,
           sigma_d_t: 0, sigma_t_d: 0.0024378, sigma_t_t: 0.030007,
           min_sigma_c_cells: 0.1, min_sigma_d_cells: 0.1, min_sigma_t_rad: 0.002}
  filter: {mode: flat, particles: 30, samples: 300}
# Goals set before the first run (not from what the filter achieved).
expect: {ate_rmse_m: 0.10, map_f1: 0.85, map_ghost_share: 0.02}
