# A rectangular corridor loop of 16 m x 14 m with 2 m wide corridors, alcoves in the outer wall,
# two rooms off the inner side (one behind an open door, one behind a closed door) and a
# cabinet: modelled on the Duke loop of ../shared/data/dpslam/loop5.log.
name: loop_corridor
walls:
  # The outer wall, counter-clockwise, with four alcoves.
  - polygon: [[0, 0], [3.5, 0], [3.5, -0.7], [4.7, -0.7], [4.7, 0], [11, 0], [11, -0.5],
              [12, -0.5], [12, 0], [16, 0], [16, 6], [16.6, 6], [16.6, 7.5], [16, 7.5],
              [16, 14], [11.5, 14], [11.5, 14.8], [10, 14.8], [10, 14], [0, 14], [0, 9],
              [-0.6, 9], [-0.6, 8], [0, 8]]
  # The inner block, with a room off the top corridor (x 6..9) and one off the bottom (x 5..8).
  - polygon: [[2, 2], [5, 2], [5, 4], [8, 4], [8, 2], [14, 2], [14, 12], [9, 12], [9, 9.5],
              [6, 9.5], [6, 12], [2, 12]]
  # Front walls of the two rooms, each side of its doorway.
  - polyline: [[6, 12], [7, 12]]
  - polyline: [[8, 12], [9, 12]]
  - polyline: [[5, 2], [6, 2]]
  - polyline: [[7, 2], [8, 2]]
  # A door recess in the inner wall of the right corridor.
  - polyline: [[14, 5], [13.7, 5], [13.7, 6], [14, 6]]
doors:
  - {from: [7, 12], to: [8, 12], open: true}
  - {from: [6, 2], to: [7, 2], open: false}
boxes:
  - {center: [0.3, 4.5], size: [0.5, 0.8]}     # a cabinet against the left wall
circles:
  - {center: [15.7, 10.5], radius_m: 0.15}    # a bin in the right corridor
