"""The response quantities of the firing study and their SI units."""

from __future__ import annotations

__all__ = ["QUANTITIES", "UNITS"]

QUANTITIES = ("displacement", "velocity", "acceleration", "bearing_force")
UNITS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2", "bearing_force": "N"}
