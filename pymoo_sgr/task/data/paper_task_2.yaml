# Task 2 of arXiv 2501.00368, transcribed from the authors' implementation
# (github.com/ahmadalashtar/soft-robots-studio-3d, commit 3f16270).
# Units: cm, degrees; z points down. Schema: docs/task_files.md.
# segment_end: the original's own orientation-segment ends, bit-exact.
version: 1
name: paper-task-2
description: four targets on a desk, four pillars in their way
n_links: 20
length_bounds: [25.0, 70.0]
angle_bounds: [-45.0, 45.0]
first_joint_fixed: true
first_joint_angle: 0.0
home_base:
  position: [0.0, 0.0, 0.0]
  orientation: [0.0, 0.0]
z_limits: [-20.0, 150.0]
targets:
- position: [70.0, 120.0, 145.0]
  orientation: [-51.63251461513847, 24.577464322682207]
  segment_end: [29.914714413428456, 51.29613311724637, 90.65360319512897]
- position: [130.0, 60.0, 145.0]
  orientation: [-32.27564431457763, 49.16263316536747]
  segment_end: [57.5202131613226, 26.584616107399725, 92.05241463436116]
- position: [130.0, -60.0, 145.0]
  orientation: [32.27564431457763, 49.16263316536747]
  segment_end: [57.52021316132263, -26.584616107399732, 92.05241463436117]
- position: [70.0, -120.0, 145.0]
  orientation: [51.63251461513847, 24.577464322682207]
  segment_end: [29.914714413428463, -51.296133117246384, 90.65360319512898]
obstacles:
- {x: 20.0, y: 50.0, z_base: 150.0, radius: 10.0, height: 150.0}
- {x: 50.0, y: 20.0, z_base: 150.0, radius: 10.0, height: 150.0}
- {x: 50.0, y: -20.0, z_base: 150.0, radius: 10.0, height: 150.0}
- {x: 20.0, y: -50.0, z_base: 150.0, radius: 10.0, height: 150.0}
