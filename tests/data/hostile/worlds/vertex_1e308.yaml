walls:
  - polygon: [[0, 0], [1e308, 0], [5, 5]]
