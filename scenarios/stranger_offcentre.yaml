# A stranger's robot (issue 11, item 7) on the office floor's first block (66 m): a 0.5-degree
# laser (361 beams over 180 degrees) 0.12 m ahead of the pivot and 0.06 m to its right, which the
# log states only in the laser pose of its FLASER lines (no PARAM); a 0.45 m wheel base; wheels
# 2 % and 3 % smaller than the odometry thinks and a -1.5 % wheel-base error. No `slam:` block:
# the filter's defaults, which have to learn this robot. Bounds: the issue's goals, as
# stranger_pivot's (scenarios/README.md, "Stranger scenarios").
name: stranger_offcentre
world: ../worlds/office_floor.yaml
seed: 41
robot: {wheel_base_m: 0.45, wheel_radius_m: 0.1, radius_m: 0.3, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.12,
        laser_offset_y_m: -0.06, laser_offset_param: false}
odometry: {rate_hz: 20, left_radius_error: -0.02, right_radius_error: -0.03,
           wheel_base_error: -0.015, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 361, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
route:
  waypoints: [[1, 1], [20, 1], [20, 15], [1, 15], [1, 1]]
  laps: 1
  speed_mps: 0.5
expect: {ate_rmse_m: 0.077, ate_ratio_to_odometry: 0.2}
