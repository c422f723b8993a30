motion: {mean_d_d: 1e308}
