walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
boxes: [{center: [3, 3], size: [0.5, 0.5], angle_deg: 1e308}]
