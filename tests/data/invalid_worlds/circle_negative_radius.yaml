# expect: circles[0].radius_m: must be greater than 0
# line: 5
circles:
  - center: [1, 1]
    radius_m: -0.5
