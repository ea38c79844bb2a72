"""The response quantities of the firing study, their SI units and reference frames.

Kinematic quantities at a journal are absolute (inertial frame) or relative to the
journal's bearing on the block (what the oil film sees, paper §5.3); the bearing force
is the spring + dashpot force between journal and block.
"""

from __future__ import annotations

__all__ = ["FRAMES", "KINEMATIC", "QUANTITIES", "RELATIVE", "UNITS"]

KINEMATIC = ("displacement", "velocity", "acceleration")
RELATIVE = tuple(f"relative_{q}" for q in KINEMATIC)
QUANTITIES = (*KINEMATIC, *RELATIVE, "bearing_force")
UNITS = {"displacement": "m", "velocity": "m/s", "acceleration": "m/s^2", "bearing_force": "N"}
UNITS |= {f"relative_{q}": UNITS[q] for q in KINEMATIC}
FRAMES = {q: "absolute (inertial frame)" for q in KINEMATIC}
FRAMES |= {q: "relative: journal minus its bearing's point on the block" for q in RELATIVE}
FRAMES["bearing_force"] = "bearing: spring + dashpot force between journal and block"
