walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
boxes: [{center: [3e5, 3], size: [0.5, 0.5]}]
