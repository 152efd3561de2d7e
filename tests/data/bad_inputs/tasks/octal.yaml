version: 1
n_links: 020
targets: [{position: [100, 0, 100]}]
