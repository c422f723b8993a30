motion:
  prior: duke
  mean_d_d: 1.0
