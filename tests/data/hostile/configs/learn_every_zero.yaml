motion:
  learn:
    every: 0
