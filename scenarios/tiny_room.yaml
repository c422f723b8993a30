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
# slam.motion: `dpslam fit-motion` on `dpslam simulate scenarios/tiny_room.yaml --sim-seed 1001`
# with --inflate 2; laser_x_m: the robot's laser_offset_m; sigma_m 0.05 m: the simulated
# laser's 0.015 m noise plus a cell of quantisation (scenarios/README.md).
slam:
  laser: {laser_x_m: 0.25, sigma_m: 0.05}
  motion: {mean_c_d: -0.0001198, mean_c_t: -0.009544, mean_d_d: 1.0003,
           mean_d_t: 0.035958, mean_t_d: -0.00030687, mean_t_t: 0.9946,
           sigma_c_d: 0.0013433, sigma_c_t: 0.085741, sigma_d_d: 0.013241,
           sigma_d_t: 0.16419, sigma_t_d: 0.00044965, sigma_t_t: 0,
           min_sigma_c_cells: 0.1, min_sigma_d_cells: 0.1, min_sigma_t_rad: 0.0082506}
  filter: {mode: flat, particles: 20, samples: 200}
expect: {ate_rmse_m: 0.018, map_f1: 0.93, map_ghost_share: 0.01,
         ate_ratio_to_odometry: 0.333}
