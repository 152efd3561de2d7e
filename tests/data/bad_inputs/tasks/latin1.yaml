version: 1
name: café
targets: [{position: [100, 0, 100]}]
