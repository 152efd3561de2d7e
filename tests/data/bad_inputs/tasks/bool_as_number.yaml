version: 1
first_joint_fixed: 0
targets: [{position: [100, 0, 100]}]
