version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{box: {center: [0, 0], half_size: 20, radius: 5, height: [80]}}]
