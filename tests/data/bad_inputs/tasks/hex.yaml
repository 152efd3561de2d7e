version: 1
n_links: 0x14
targets: [{position: [100, 0, 100]}]
