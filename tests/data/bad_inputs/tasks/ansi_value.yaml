version: 1
n_links: "\e[31mtwenty"
targets: [{position: [100, 0, 100]}]
