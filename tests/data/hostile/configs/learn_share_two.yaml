motion: {learn: {min_sigma_share: 2}}
