"""Darcy's law from a sweep of body forces: the least-squares line of the mean velocity
against the body force, whose slope times nu is the permeability."""

import numpy as np


def darcy_line(body_forces, velocities):
    """(slope [m/s per N/kg], intercept [m/s], R^2) of velocities [m/s] against body forces
    [N/kg] by least squares; through the origin for a single force."""
    b = np.asarray(body_forces, dtype=float)
    u = np.asarray(velocities, dtype=float)
    if b.size < 2:
        return float(u[0] / b[0]), 0.0, 1.0
    slope, intercept = np.polyfit(b, u, 1)
    residual = u - (slope * b + intercept)
    spread = float(np.sum((u - u.mean()) ** 2))
    r2 = 1.0 - float(np.sum(residual**2)) / spread if spread > 0 else 1.0
    return float(slope), float(intercept), r2


def with_inertia(k_stokes, ratios, body_forces):
    """k with inertia [m^2] at each body force: the Stokes k times k_NS / k_Stokes of the
    FEM's nearest force (``ratios``: [{body_force, k_ratio}], femref.media's)."""
    return [k_stokes * min(ratios, key=lambda e: abs(e["body_force"] - b))["k_ratio"]
            for b in body_forces]
