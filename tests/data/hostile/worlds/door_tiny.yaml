walls:
  - polygon: [[0, 0], [5, 0], [5, 4], [0, 4]]
doors: [{from: [2, 2], to: [2, 2.001]}]
