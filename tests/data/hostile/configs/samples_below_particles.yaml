filter: {particles: 10, samples: 5}
