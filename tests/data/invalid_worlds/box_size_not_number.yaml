# expect: boxes[0].size: must be a list of numbers
boxes:
  - {center: [1, 1], size: [wide, 1]}
