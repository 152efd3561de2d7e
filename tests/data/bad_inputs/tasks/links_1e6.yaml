version: 1
n_links: 1000000
targets: [{position: [100, 0, 100]}]
