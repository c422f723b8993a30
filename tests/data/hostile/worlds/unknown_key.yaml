walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
roof: true
