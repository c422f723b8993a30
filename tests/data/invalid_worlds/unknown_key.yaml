# expect: wals: unknown key
# line: 3
wals:
  - polygon: [[0, 0], [1, 0], [1, 1]]
