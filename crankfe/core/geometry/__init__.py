"""Crank geometry and exact mass properties: shapes, regions, sections, checks."""
