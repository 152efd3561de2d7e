version: 1
targets: [{position: [100, 0, 100]}]
obstacles: [{wall_with_hole: {start: [60, 40], end: [60, -40], radius: 5, height: 80, hole_center: [60, 0], hole_width: 1000}}]
