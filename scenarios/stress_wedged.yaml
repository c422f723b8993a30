# The robot drives into the inner wall of the loop corridor and stays wedged against it for
# about 3 s with its wheels turning (the encoders count 1.5 m the robot never makes), then
# backs off and drives on. No outlier mixture and no recovery: the filter is meant to lose
# track here, for the lost-track detector (issue 15; tests/CMakeLists.txt checks when it fires).
# Its bounds are the fast set's goals, which it misses: label slow.
name: stress_wedged
seed: 11
world: ../worlds/loop_corridor.yaml
start: [1.0, 1.0, 0]
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.002, right_radius_error: -0.001,
           wheel_base_error: 0.01, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
commands:
  - {v: 0.5, w: 0.0, duration_s: 18}       # east along the bottom corridor to x = 10
  - {v: 0.0, w: 0.785, duration_s: 2}      # turn left to face the inner wall (y = 2)
  - {v: 0.5, w: 0.0, duration_s: 4.5}      # 0.7 m to the wall, then about 3 s wedged
  - {v: -0.3, w: 0.0, duration_s: 2}       # back off
  - {v: 0.0, w: -0.785, duration_s: 2}     # face east again
  - {v: 0.5, w: 0.0, duration_s: 7}        # on along the corridor
# slam: the loop robot's motion fit (as stress_bump, scenarios/README.md), no outlier mixture,
# no recovery, and no scan-matched proposals (motion.scan_match_share: 0; on by default, they
# follow the scans through the wedge and the run would not lose track).
slam:
  laser: {laser_x_m: 0.25, sigma_m: 0.05}
  motion: {mean_c_d: 7.7761e-08, mean_c_t: -0.0010467, mean_d_d: 1.0003,
           mean_d_t: -0.018836, mean_t_d: -0.00016265, mean_t_t: 0.98497,
           sigma_c_d: 6.2437e-05, sigma_c_t: 0.26734, sigma_d_d: 0.0064406,
           sigma_d_t: 0, sigma_t_d: 0.0024378, sigma_t_t: 0.030007,
           min_sigma_c_cells: 0.1, min_sigma_d_cells: 0.1, min_sigma_t_rad: 0.002,
           scan_match_share: 0}
  filter: {mode: flat, particles: 30, samples: 300}
expect: {ate_rmse_m: 0.05, map_f1: 0.90, map_ghost_share: 0.01, ate_ratio_to_odometry: 0.333}
