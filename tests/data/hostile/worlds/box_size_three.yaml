walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
boxes: [{center: [2, 2], size: [1, 1, 1]}]
