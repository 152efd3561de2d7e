version: 1
targets: [{position: [60, 0, 100]}]
obstacles: [{x: 60, y: 0, z_base: 150, radius: 10, height: 100}]
