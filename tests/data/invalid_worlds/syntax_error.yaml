# expect: YAML syntax error
walls: [[[0, 0], [1, 0]
name: broken
