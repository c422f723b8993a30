walls:
  - polyline: [[0, 0], [.inf, 0]]
