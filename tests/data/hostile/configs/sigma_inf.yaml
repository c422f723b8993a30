laser: {sigma_m: .inf}
