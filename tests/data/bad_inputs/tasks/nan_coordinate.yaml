version: 1
targets: [{position: [100, .nan, 100]}]
