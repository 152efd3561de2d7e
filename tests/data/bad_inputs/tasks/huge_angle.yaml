version: 1
targets: [{position: [100, 0, 100], orientation: [1.0e308, 0]}]
