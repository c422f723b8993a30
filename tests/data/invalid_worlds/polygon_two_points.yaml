# expect: walls[0].polygon: needs at least 3 points
walls:
  - polygon: [[0, 0], [1, 0]]
