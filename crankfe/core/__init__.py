"""crankfe numerical core: geometry, elements, model, assembly and solvers.

Imports numpy and scipy only; knows nothing of YAML, HDF5 or the command line.
"""
