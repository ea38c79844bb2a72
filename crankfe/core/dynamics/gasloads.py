"""Internal gas loads: the gas force on a crank pin and its reactions on the engine block.

Slider-crank kinematics (J. B. Heywood, *Internal Combustion Engine Fundamentals*, 1988,
§2.2; C. F. Taylor, *The Internal-Combustion Engine in Theory and Practice*, vol. 2,
1985, ch. 8).  Cylinder axis +y through the pin's axial station x_c, crank radius r,
conrod length l, λ = r/l, crank angle θ from top dead centre turning from +y towards
+z.  The crank pin is at r (cos θ, sin θ), the conrod angle β is sin β = λ sin θ, the
piston pin at height

    y_p = r cos θ + l cos β.

With the piston's own inertia left out (it is an external shaking force), the gas
force F_g = π D² p / 4 pushes the piston down, the head up (+F_g along +y) and,
through the conrod (a two-force member), the crank pin by

    F_pin = (−F_g, F_g tan β)        (y, z; tan β the side-thrust ratio),

whose line of action passes through the piston pin.  The cylinder wall takes the side
thrust −F_g tan β (z) at the piston pin.  Hence on the shaft the torque about the crank
axis is y_p F_z = F_g r sin(θ + β)/cos β (the gas torque), and on the block the
opposite: shaft + block carry zero resultant force and moment.

The FE shaft is linearised at its reference position (paper §3.2): F_pin acts at the
pin node with an extra moment about x so that its torque about the crank axis is the
line of action's one.  The block is rigid (one node at its CG), so the head force
(along the cylinder axis) and the wall force may both be applied at the piston pin.
Numpy only.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "BLOCK_DIRECTIONS",
    "PIN_DIRECTIONS",
    "block_reaction",
    "conrod_tan",
    "gas_torque",
    "internal_load",
    "pin_load",
    "piston_height",
]

PIN_DIRECTIONS = ("uy", "uz", "rx")
BLOCK_DIRECTIONS = ("uy", "uz", "rx", "ry", "rz")


def conrod_tan(radius: float, conrod: float, theta: np.ndarray) -> np.ndarray:
    """tan β of the conrod angle, sin β = (r/l) sin θ (θ [rad] from TDC)."""
    s = radius / conrod * np.sin(theta)
    return s / np.sqrt(1.0 - s * s)


def piston_height(radius: float, conrod: float, theta: np.ndarray) -> np.ndarray:
    """y_p = r cos θ + l cos β [m] above the crank axis (Heywood Eq. 2.4)."""
    return radius * np.cos(theta) + np.sqrt(conrod**2 - (radius * np.sin(theta)) ** 2)


def gas_torque(force: np.ndarray, radius: float, conrod: float, theta: np.ndarray) -> np.ndarray:
    """T = F_g r sin(θ + β)/cos β [N m] on the shaft about +x (Taylor vol. 2, ch. 8)."""
    beta = np.arcsin(radius / conrod * np.sin(theta))
    return force * radius * np.sin(theta + beta) / np.cos(beta)


def pin_load(
    fy: np.ndarray,
    fz: np.ndarray,
    pin_yz: tuple[float, float],
    y_piston: np.ndarray,
    gamma: float = 0.0,
) -> np.ndarray:
    """(…, 3) load (F_y, F_z, M_x) at the pin node (y₀, z₀) whose torque about the crank
    axis, y₀ F_z − z₀ F_y + M_x, is that of a line of action through the piston pin at
    y_p along the cylinder axis (at γ from +y): y_p F_l, F_l = −F_y sin γ + F_z cos γ."""
    y0, z0 = pin_yz
    f_l = -np.asarray(fy) * np.sin(gamma) + np.asarray(fz) * np.cos(gamma)
    mx = y_piston * f_l - y0 * fz + z0 * fy
    return np.stack(np.broadcast_arrays(fy, fz, mx), axis=-1)


def block_reaction(
    fy: np.ndarray,
    fz: np.ndarray,
    x_cyl: float,
    y_piston: np.ndarray,
    cg: np.ndarray,
    gamma: float = 0.0,
) -> np.ndarray:
    """(…, 5) reaction (F_y, F_z, M_x, M_y, M_z) at the block's CG of a pin force
    (F_y, F_z): −(F_y, F_z) at the piston pin (x_c, y_p cos γ, y_p sin γ), moments d × R
    about the CG."""
    dx = x_cyl - cg[0]
    dy = np.asarray(y_piston) * np.cos(gamma) - cg[1]
    dz = np.asarray(y_piston) * np.sin(gamma) - cg[2]
    ry, rz = -np.asarray(fy), -np.asarray(fz)
    # d × R with R = (0, R_y, R_z): (d_y R_z − d_z R_y, −d_x R_z, d_x R_y)
    out = (ry, rz, dy * rz - dz * ry, -dx * rz, dx * ry)
    return np.stack(np.broadcast_arrays(*out), axis=-1)


def internal_load(
    fy: float | np.ndarray,
    fz: float | np.ndarray,
    pin_yz: tuple[float, float],
    y_piston: np.ndarray | None,
    x_cyl: float,
    cg: tuple[float, float, float] | None,
    gamma: float = 0.0,
) -> tuple[list[tuple[str, str]], np.ndarray]:
    """(("pin" | "block", direction) …, (…, n) loads) of a pin force (F_y, F_z): at the pin
    (uy, uz; with rx when the piston-pin height is known, :func:`pin_load`) and, with a
    block (CG ``cg``), its reaction there (:func:`block_reaction`)."""
    fy, fz = np.asarray(fy), np.asarray(fz)
    if y_piston is None:
        cols = np.stack(np.broadcast_arrays(fy, fz), axis=-1)
        dirs = [("pin", "uy"), ("pin", "uz")]
        y_piston = np.zeros(())
    else:
        cols = pin_load(fy, fz, pin_yz, y_piston, gamma)
        dirs = [("pin", d) for d in PIN_DIRECTIONS]
    if cg is not None:
        reaction = block_reaction(fy, fz, x_cyl, np.asarray(y_piston), np.asarray(cg), gamma)
        lead = np.broadcast_shapes(cols.shape[:-1], reaction.shape[:-1])
        cols = np.concatenate([np.broadcast_to(cols, (*lead, cols.shape[-1])),
                               np.broadcast_to(reaction, (*lead, 5))], axis=-1)  # fmt: skip
        dirs += [("block", d) for d in BLOCK_DIRECTIONS]
    return dirs, cols
