"""Snakemake job: a user's sample, SPH against FEM (porescale.samples.comparison): the
record results/summary.json holds under samples.NAME, and its Darcy table."""

import pandas as pd

from porescale import io, jobs, samples

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
record = samples.comparison(io.read_json(smk.input.geometry), io.read_json(smk.input.fem),
                            [io.read_json(path) for path in smk.input.sph],
                            smk.params.fluid["kinematic_viscosity"])
s, f = record["sph"], record["fem"]
log.info("%s: SPH k = %.5g m^2 (R^2 %.6f) at %d across; FEM k = %.5g m^2 (extrapolation error "
         "%.2g%%): SPH - FEM %+.2f%% (Stokes), %s (Navier-Stokes at each force)",
         smk.wildcards.sample, s["k_darcy"], s["r2"], s["resolution"], f["k_darcy"],
         100 * record["extrapolation_rel_error"], 100 * record["k_rel_diff"],
         ", ".join(f"{100 * d:+.2f}%" for d in record["k_rel_diff_navier_stokes"]))
io.write_dataframe(smk.output.table, pd.DataFrame({
    "body_force": record["body_forces"], "u_superficial_sph": s["u_superficial"],
    "k_sph": s["k_per_force"], "k_fem_stokes": [f["k_darcy"]] * len(record["body_forces"]),
    "k_fem_navier_stokes": f["k_navier_stokes"], "reynolds": record["reynolds"]}))
io.write_json(smk.output.record, record)
