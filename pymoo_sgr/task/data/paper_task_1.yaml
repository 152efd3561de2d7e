# Task 1 of arXiv 2501.00368, transcribed from the authors' implementation
# (github.com/ahmadalashtar/soft-robots-studio-3d, commit 3f16270).
# Units: cm, degrees; z points down. Schema: docs/task_files.md.
# segment_end: the original's own orientation-segment ends, bit-exact.
version: 1
name: paper-task-1
description: two targets on two pillars, three more pillars as obstacles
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
- position: [145.0, -30.0, 100.0]
  orientation: [-15.0, 65.0]
  segment_end: [57.491528853646585, -40.528061098181595, 60.59221166919184]
- position: [145.0, 30.0, 100.0]
  orientation: [15.0, 65.0]
  segment_end: [57.4915288536466, 40.52806109818159, 60.59221166919185]
obstacles:
- {x: 85.0, y: 0.0, z_base: 150.0, radius: 12.5, height: 150.0}
- {x: 45.0, y: 40.79492, z_base: 150.0, radius: 12.5, height: 150.0}
- {x: 45.0, y: -40.79492, z_base: 150.0, radius: 12.5, height: 150.0}
- {x: 145.0, y: -30.0, z_base: 150.0, radius: 12.5, height: 45.0}
- {x: 145.0, y: 30.0, z_base: 150.0, radius: 12.5, height: 45.0}
