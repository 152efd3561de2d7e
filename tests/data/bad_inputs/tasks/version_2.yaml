version: 2
targets: [{position: [100, 0, 100]}]
