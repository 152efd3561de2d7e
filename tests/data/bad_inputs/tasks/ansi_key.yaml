version: 1
"\e[2J\e[31mcolour": red
targets: [{position: [100, 0, 100]}]
