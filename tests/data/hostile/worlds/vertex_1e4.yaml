walls:
  - polyline: [[0, 0], [10000, 0]]
