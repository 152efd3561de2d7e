version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{wall: {end: [60, -40], radius: 5, height: 80}}]
