"""Condensation of 3D parts: Craig-Bampton, multifrontal solves, core reuse, the store."""
