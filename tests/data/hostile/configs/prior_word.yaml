motion: {prior: duck}
