version: 1
n_links: 1:30
targets: [{position: [100, 0, 100]}]
