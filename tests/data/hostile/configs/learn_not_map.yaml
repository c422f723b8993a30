motion: {learn: 3}
