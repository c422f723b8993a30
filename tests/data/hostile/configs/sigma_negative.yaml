motion: {sigma_c_d: -1}
