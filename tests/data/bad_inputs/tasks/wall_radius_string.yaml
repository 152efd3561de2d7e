version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{wall: {start: [60, 40], end: [60, -40], radius: five, height: 80}}]
