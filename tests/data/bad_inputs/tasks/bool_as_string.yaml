version: 1
first_joint_fixed: "no"
targets: [{position: [100, 0, 100]}]
