walls:
  - polyline: [[0, 0], [east, 0]]
