filter:
  particles: 1e12
