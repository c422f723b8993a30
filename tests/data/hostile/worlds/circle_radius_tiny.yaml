walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
circles: [{center: [3, 3], radius_m: 1e-9}]
