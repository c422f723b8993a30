lasers: {sigma_m: 1}
