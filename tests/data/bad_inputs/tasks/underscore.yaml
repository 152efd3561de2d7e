version: 1
n_links: 2_0
targets: [{position: [100, 0, 100]}]
