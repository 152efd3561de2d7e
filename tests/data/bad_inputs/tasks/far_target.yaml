version: 1
targets: [{position: [1.0e308, 0, 100]}]
