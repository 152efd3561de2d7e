version: 1
targets: &t [*t]
