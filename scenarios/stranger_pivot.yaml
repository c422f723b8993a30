# A stranger's robot (issue 11, item 7), round and B21-like, on one lap of the corridor loop: a
# 0.5-degree laser (361 beams over 180 degrees) at the pivot, stated by PARAM; a 0.4 m wheel base;
# wheels 2.5 % and 2 % larger than the odometry thinks and a 2 % wheel-base error (ten times the
# loop robot's). No `slam:` block: the filter's defaults, which have to learn this robot.
# Bounds: the issue's goals (ATE at most 1/5 of raw odometry's, and within 1.5x of the same
# build with a truth-fitted motion model: scenarios/README.md, "Stranger scenarios").
name: stranger_pivot
world: ../worlds/loop_corridor.yaml
seed: 31
robot: {wheel_base_m: 0.4, wheel_radius_m: 0.09, radius_m: 0.26, max_speed_mps: 1.0,
        max_accel_mps2: 1.0, max_turn_rate_radps: 1.5, laser_offset_m: 0.0}
odometry: {rate_hz: 20, left_radius_error: 0.025, right_radius_error: 0.02,
           wheel_base_error: 0.02, ticks_per_rev: 4096, noise: 0.005}
laser: {beams: 361, fov_deg: 180, max_range_m: 8.0, rate_hz: 5, range_sigma_m: 0.015,
        spurious_rate: 0.001, dropout_rate: 0.002}
route:
  waypoints: [[1, 1], [15, 1], [15, 13], [1, 13]]
  laps: 1
  speed_mps: 0.5
expect: {ate_rmse_m: 0.042, ate_ratio_to_odometry: 0.2}
