version: 1
length_bounds: [25, .inf]
targets: [{position: [100, 0, 100]}]
