# expect: doors[0].open: must be true or false, not 'ajar'
doors:
  - {from: [0, 0], to: [1, 0], open: ajar}
