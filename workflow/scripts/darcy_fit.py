"""Snakemake job: Darcy fit of the SPH mean velocities against body force on one medium.

u(b) = slope b + intercept by least squares, for the superficial and the intrinsic average;
k_darcy = nu * slope (superficial), k_eq11 = nu * slope (intrinsic, the paper's Eq. 11).
The FEM (Stokes, linear in b) gives k_darcy directly.
"""

import numpy as np
import pandas as pd

from porescale import io, jobs
from porescale.darcy import darcy_line, with_inertia

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
nu = smk.params.fluid["kinematic_viscosity"]
geometry = io.read_json(smk.input.geometry)
fem = io.read_json(smk.input.fem)
runs = sorted((io.read_json(p) for p in smk.input.sph), key=lambda r: r["body_force"])
b = np.array([r["body_force"] for r in runs])


u_s = np.array([r["u_superficial"] for r in runs])
u_i = np.array([r["u_intrinsic"] for r in runs])
slope, intercept, r2 = darcy_line(b, u_s)
slope_i, intercept_i, r2_i = darcy_line(b, u_i)
k_sph = nu * slope
k_diff = (k_sph - fem["k_darcy"]) / fem["k_darcy"]
k_per_force = [nu * u / f for u, f in zip(u_s, b)]
k_ns = with_inertia(fem["k_darcy"], fem["navier_stokes"], b)
log.info("%s: SPH u_s = %.6g b %+.3g m/s (R^2 = %.6f): k = %.5g m^2; FEM k = %.5g m^2 "
         "(%+.2f%%); Eq. 11 (intrinsic) k = %.5g m^2; against FEM with inertia at each b: %s",
         geometry["medium"], slope, intercept, r2, k_sph, fem["k_darcy"], 100 * k_diff,
         nu * slope_i, ", ".join(f"{100 * (k / kn - 1):+.2f}%" for k, kn in zip(k_per_force,
                                                                                 k_ns)))
record = {
    "porosity": geometry["porosity"], "percolates": geometry["percolates"],
    "body_forces": b.tolist(),
    "sph": {"resolution": runs[0]["resolution"], "u_superficial": u_s.tolist(),
            "u_intrinsic": u_i.tolist(), "slope": slope, "intercept": intercept, "r2": r2,
            "slope_intrinsic": slope_i, "intercept_intrinsic": intercept_i,
            "r2_intrinsic": r2_i, "k_darcy": k_sph, "k_eq11": nu * slope_i,
            "k_per_force": k_per_force,
            "scatter": [r["scatter"] for r in runs],
            "standard_error": [r["standard_error"] for r in runs],
            "average_time": [r["average_time"] for r in runs],
            "steps": [r["steps"] for r in runs],
            "wall_s": float(sum(r["wall_s"] for r in runs)),
            "lattice_porosity": runs[0]["lattice_porosity"]},
    "fem": {"dofs": fem["dofs"], "k_darcy": fem["k_darcy"], "wall_s": fem["wall_s"],
            "k_level_rel_change": fem["k_level_rel_change"],
            **{k: fem[k] for k in ("k_pixels", "k_rasters", "rasters", "raster_order",
                                   "k_extrapolation_error") if k in fem},
            "u_superficial": [fem["u_superficial_per_force"] * f for f in b],
            "k_navier_stokes": k_ns},
    "k_rel_diff": k_diff,
    # against FEM with inertia at each body force: SPH carries inertia
    "k_rel_diff_navier_stokes": [k / kn - 1.0 for k, kn in zip(k_per_force, k_ns)],
    **({"k_rel_diff_pixels": (k_sph - fem["k_pixels"]) / fem["k_pixels"]}
       if "k_pixels" in fem else {}),
    "k_paper": smk.params.k_paper,
    "throat_spacings": geometry["throat_spacings"],
}
# the same medium on finer SPH lattices at the first force, against the same FEM k
record["resolution_check"] = [
    {"resolution": r["resolution"], "body_force": r["body_force"], "k_darcy": r["k_darcy"],
     "k_rel_diff": (r["k_darcy"] - fem["k_darcy"]) / fem["k_darcy"],
     "k_rel_diff_navier_stokes": r["k_darcy"] / with_inertia(
         fem["k_darcy"], fem["navier_stokes"], [r["body_force"]])[0] - 1.0,
     "steady_time": r["steady_time"], "scatter": r["scatter"],
     "standard_error": r["standard_error"], "average_time": r["average_time"],
     "steps": r["steps"], "wall_s": r["wall_s"]}
    for r in sorted((io.read_json(p) for p in smk.input.finer), key=lambda r: r["resolution"])]
for c in record["resolution_check"]:
    log.info("%s at %d across, b = %g: k = %.5g m^2 (%+.2f%% against FEM)", geometry["medium"],
             c["resolution"], c["body_force"], c["k_darcy"], 100 * c["k_rel_diff"])
if geometry["medium"] == "random":
    record.update(cylinder_diameter=geometry["cylinder_diameter"], seed=geometry["seed"],
                  discs=geometry["discs"], target_diameter=geometry["target_diameter"])
io.write_dataframe(smk.output.table, pd.DataFrame({
    "body_force": b, "u_superficial_sph": u_s, "u_intrinsic_sph": u_i,
    "u_superficial_fem": record["fem"]["u_superficial"],
    "k_sph": record["sph"]["k_per_force"]}))
io.write_json(smk.output.record, record)
