world: [tiny
