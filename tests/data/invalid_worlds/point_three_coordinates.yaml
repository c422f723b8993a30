# expect: walls[0].polyline: each point must be [x, y]
# line: 4
walls:
  - polyline: [[0, 0, 0], [1, 0]]
