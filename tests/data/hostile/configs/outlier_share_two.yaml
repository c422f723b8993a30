motion: {outlier_share: 2}
