version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{x: 300, y: 0, z_base: 150, radius: 1.0e300, height: 10}]
