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
# slam.motion: `dpslam fit-motion` on `dpslam simulate scenarios/loop_5laps.yaml --sim-seed 1001`
# with --inflate 2; laser_x_m: the robot's laser_offset_m; sigma_m 0.05 m: the simulated
# laser's 0.015 m noise plus a cell of quantisation (scenarios/README.md). outlier_*: the
# rare-event mixture of the motion model (slam/include/dpslam/slam_options.hpp): a quarter of
# each variable's draws are 3 cells / 0.15 rad wide, so that some proposals follow a jump.
# filter.recovery_drop: a bump needs all three at once; when the best log weight collapses
# (normally -25 to -70, about -410 at a bump) the iteration also scores 4 x S wide proposals.
slam:
  laser: {laser_x_m: 0.25, sigma_m: 0.05}
  motion: {mean_c_d: 7.7761e-08, mean_c_t: -0.0010467, mean_d_d: 1.0003,
           mean_d_t: -0.018836, mean_t_d: -0.00016265, mean_t_t: 0.98497,
           sigma_c_d: 6.2437e-05, sigma_c_t: 0.26734, sigma_d_d: 0.0064406,
           sigma_d_t: 0, sigma_t_d: 0.0024378, sigma_t_t: 0.030007,
           min_sigma_c_cells: 0.1, min_sigma_d_cells: 0.1, min_sigma_t_rad: 0.002,
           outlier_share: 0.25, outlier_sigma_c_cells: 3, outlier_sigma_d_cells: 3,
           outlier_sigma_t_rad: 0.15}
  filter: {mode: flat, particles: 30, samples: 300, recovery_drop: 100}
expect: {ate_rmse_m: 0.098, loop_closure_error_max_m: 0.227, map_f1: 0.85,
         map_ghost_share: 0.01, ate_ratio_to_odometry: 0.059}
