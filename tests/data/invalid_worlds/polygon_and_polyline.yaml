# expect: walls[0]: needs exactly one of 'polygon' or 'polyline'
walls:
  - {polygon: [[0, 0], [1, 0], [1, 1]], polyline: [[0, 0], [1, 1]]}
