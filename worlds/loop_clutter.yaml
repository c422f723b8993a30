# The corridor loop of loop_corridor.yaml with clutter left in the corridors (crates, a trolley,
# a bin): a robot that follows a route planned before the clutter was there pushes against it.
# Everything but the clutter (the last boxes and circles) is loop_corridor's.
name: loop_clutter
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
  # Clutter.
  - {center: [6.3, 1.0], size: [0.6, 0.6]}     # a crate in the middle of the bottom corridor
  - {center: [8.5, 13.0], size: [0.6, 0.6]}    # a crate in the middle of the top corridor
  - {center: [15.55, 4.0], size: [0.9, 0.5]}   # a trolley against the right outer wall
circles:
  - {center: [15.7, 10.5], radius_m: 0.15}    # a bin in the right corridor
  - {center: [1.35, 9.6], radius_m: 0.25}     # a bin near the left alcove
