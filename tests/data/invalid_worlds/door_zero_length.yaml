# expect: doors[0].to: a door needs two distinct end points
doors:
  - {from: [1, 1], to: [1, 1]}
