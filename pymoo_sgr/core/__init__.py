"""The floor of the package: what every other room may use and which imports nothing of
theirs — errors, size limits, the validation of user input, the file readers, names and
options, atomic writes, the numba set-up and cache guard, the heap tuning.

The modules here import only each other (and the standard library, numpy, numba); this
``__init__`` imports nothing, so ``import pymoo_sgr.core.errors`` stays cheap.
"""
