version: 1
n_links: 900
targets:
  - {position: [100, 0, 100]}
  - {position: [101, 0, 100]}
  - {position: [102, 0, 100]}
  - {position: [103, 0, 100]}
  - {position: [104, 0, 100]}
  - {position: [105, 0, 100]}
  - {position: [106, 0, 100]}
  - {position: [107, 0, 100]}
  - {position: [108, 0, 100]}
  - {position: [109, 0, 100]}
  - {position: [110, 0, 100]}
  - {position: [111, 0, 100]}
  - {position: [112, 0, 100]}
  - {position: [113, 0, 100]}
  - {position: [114, 0, 100]}
  - {position: [115, 0, 100]}
  - {position: [116, 0, 100]}
  - {position: [117, 0, 100]}
  - {position: [118, 0, 100]}
  - {position: [119, 0, 100]}
