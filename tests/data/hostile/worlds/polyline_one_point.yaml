walls:
  - polyline: [[0, 0]]
