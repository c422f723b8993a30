motion: {learn: {enabled: maybe}}
