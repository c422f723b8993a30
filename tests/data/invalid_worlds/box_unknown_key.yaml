# expect: boxes[0].centre: unknown key
boxes:
  - {centre: [1, 1], size: [1, 1]}
