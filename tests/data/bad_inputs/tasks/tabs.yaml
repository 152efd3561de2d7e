version: 1
targets:
	- {position: [100, 0, 100]}
