# A 5 m x 4 m room with a box and a pillar: the smallest world for fast tests.
name: tiny_room
walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
boxes:
  - {center: [3.5, 2.8], size: [0.6, 0.4], angle_deg: 20}
circles:
  - {center: [1.2, 3.0], radius_m: 0.2}
