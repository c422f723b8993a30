filter: {recovery_factor: 1e9}
