# Task 3 of arXiv 2501.00368, transcribed from the authors' implementation
# (github.com/ahmadalashtar/soft-robots-studio-3d, commit 3f16270).
# Units: cm, degrees; z points down. Schema: docs/task_files.md.
# segment_end: the original's own orientation-segment ends, bit-exact.
version: 1
name: paper-task-3
description: eight targets on eight pillars behind a wall of eight pillars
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
- position: [175.0, -163.0, 114.99999999999999]
  orientation: [54.79620991747453, 41.25924206821855]
  segment_end: [64.30591061179265, -59.86468758063839, 42.267768277551156]
- position: [175.0, -114.99999999999999, 114.99999999999999]
  orientation: [45.0, 47.09744829896731]
  segment_end: [67.00040092824469, -44.12986745768853, 44.12986745768853]
- position: [175.0, -69.0, 114.99999999999999]
  orientation: [30.96375653207352, 52.53511651715029]
  segment_end: [58.23831718981329, -22.971779950140508, 38.23728157818958]
- position: [175.0, -23.0, 114.99999999999999]
  orientation: [11.309932474020215, 56.17171269008289]
  segment_end: [68.73292041004305, -9.061237454506248, 45.17830871706798]
- position: [175.0, 23.0, 114.99999999999999]
  orientation: [-11.309932474020215, 56.17171269008289]
  segment_end: [68.73292041004305, 9.061237454506248, 45.17830871706798]
- position: [175.0, 69.0, 114.99999999999999]
  orientation: [-30.96375653207352, 52.53511651715029]
  segment_end: [58.23831718981329, 22.971779950140508, 38.23728157818958]
- position: [175.0, 114.99999999999999, 114.99999999999999]
  orientation: [-45.0, 47.09744829896731]
  segment_end: [67.0004009282447, 44.12986745768855, 44.12986745768855]
- position: [175.0, 161.0, 114.99999999999999]
  orientation: [-54.46232220802562, 41.49253124236632]
  segment_end: [64.72820935135758, 59.54329970486897, 42.64973011740655]
obstacles:
- {x: 57.49999999999999, y: -11.5, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: 11.5, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: -50.599999999999994, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: 50.599999999999994, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: -92.0, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: 92.0, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: -114.99999999999999, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 57.49999999999999, y: 114.99999999999999, z_base: 150.0, radius: 11.5, height: 150.0}
- {x: 175.0, y: -163.0, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: -114.99999999999999, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: -69.0, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: -23.0, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: 23.0, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: 69.0, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: 114.99999999999999, z_base: 150.0, radius: 11.5, height: 30.0}
- {x: 175.0, y: 161.0, z_base: 150.0, radius: 11.5, height: 30.0}
