version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{wall: {start: [0, 500], end: [100000, 500], radius: 0.0005, height: 10}}]
