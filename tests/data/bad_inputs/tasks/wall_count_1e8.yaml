version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{wall: {start: [0, 500], end: [1000, 500], radius: 1, height: 10, count: 100000000}}]
