# One lap of the corridor loop among clutter that the route was planned without (worlds/
# loop_clutter.yaml): the robot drives into a crate in the bottom and in the top corridor and
# stays wedged against it while its wheels keep turning, until the navigator gives the waypoint
# up (route.stuck_timeout_s) and goes round; it grazes a trolley and a bin on the way. Every
# contact is in events.csv. The robot and odometry are loop_1lap's; no `slam:` block: defaults.
name: stress_clutter
world: ../worlds/loop_clutter.yaml
seed: 81
robot: {wheel_base_m: 0.5, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.25}
odometry: {rate_hz: 20, left_radius_error: 0.002, right_radius_error: -0.001,
           wheel_base_error: 0.01, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 181, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
route:
  # (6.3, 1.0) and (8.5, 13.0) lie inside the crates.
  waypoints: [[1, 1], [6.3, 1.0], [7.3, 1.65], [15, 1], [15, 13], [8.5, 13.0], [7.6, 13.65],
              [1, 13]]
  laps: 1
  speed_mps: 0.5
  stuck_timeout_s: 4
expect: {ate_rmse_m: 0.10, ate_ratio_to_odometry: 0.2}
