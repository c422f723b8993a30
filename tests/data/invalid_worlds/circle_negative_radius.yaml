# expect: circles[0].radius_m: -0.5 is outside the allowed range [0.005, 2000] m
# line: 5
circles:
  - center: [1, 1]
    radius_m: -0.5
