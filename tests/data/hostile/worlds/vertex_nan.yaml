walls:
  - polyline: [[0, 0], [.nan, 0]]
