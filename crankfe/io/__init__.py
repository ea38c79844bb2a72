"""crankfe I/O layer: YAML case files, units, HDF5 results and summary tables.

Imports yaml, pydantic and h5py; the numerical core (:mod:`crankfe.core`) never imports
this package.
"""
