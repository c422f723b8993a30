filter:
  particles: 5
  particles: 6
