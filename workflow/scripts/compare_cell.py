"""Snakemake job: SPH against the FEM reference on one regular cell, at every resolution.

Norms: k_rel_diff = (k_sph - k_fem) / k_fem against the converged Stokes FEM on the exact
shape, k_rel_diff_navier_stokes against its Navier-Stokes solve at the same body force (the
matching physics: SPH carries inertia);
k_rel_diff_lattice the same against FEM on the solid as the lattice sees it (its points
inside the obstacle, as pixels), which isolates the SPH scheme's error from the staircase
error of a particle lattice; profile_l2_rel_error = ||u_sph - u_fem||_2 /
||u_fem||_2 over the profile points of a line (x = L/2 "mid", x = L "outlet"), the FEM
profile taken on the same points.
"""

import numpy as np
import pandas as pd

from porescale import io, jobs, ladder

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
fem = io.read_json(smk.input.fem)
fem_prof = pd.read_csv(smk.input.fem_profiles)
rows, by_resolution = [], {}
for rec_path, prof_path, lat_path in zip(smk.input.sph, smk.input.sph_profiles,
                                         smk.input.fem_lattice):
    sph = io.read_json(rec_path)
    lattice = io.read_json(lat_path)
    k_diff_lattice = (sph["k_darcy"] - lattice["k_darcy"]) / lattice["k_darcy"]
    prof = pd.read_csv(prof_path)
    errors = {}
    for line in ("mid", "outlet"):
        ref = np.interp(prof["y"], fem_prof["y"], fem_prof[f"u_{line}"])
        errors[line] = float(np.linalg.norm(prof[f"u_{line}"] - ref) / np.linalg.norm(ref))
    k_diff = (sph["k_darcy"] - fem["fem"]["k_darcy"]) / fem["fem"]["k_darcy"]
    k_diff_ns = sph["k_darcy"] / fem["fem"]["k_navier_stokes"] - 1.0
    by_resolution[sph["resolution"]] = {"sph": sph, "k_rel_diff": k_diff,
                                        "k_rel_diff_navier_stokes": k_diff_ns,
                                        "k_rel_diff_lattice": k_diff_lattice,
                                        "k_fem_lattice": lattice["k_darcy"],
                                        "profile_l2_rel_error": errors}
    rows.append({"resolution": sph["resolution"], "k_sph": sph["k_darcy"],
                 "k_fem": fem["fem"]["k_darcy"], "k_rel_diff": k_diff,
                 "k_rel_diff_navier_stokes": k_diff_ns,
                 "k_fem_lattice": lattice["k_darcy"], "k_rel_diff_lattice": k_diff_lattice,
                 "lattice_porosity": lattice["porosity"],
                 "profile_l2_mid": errors["mid"], "profile_l2_outlet": errors["outlet"],
                 "scatter": sph["scatter"], "standard_error": sph["standard_error"],
                 "average_time": sph["average_time"], "steps": sph["steps"],
                 "wall_s": sph["wall_s"], "particles": sph["particles"],
                 "steady_time": sph["steady_time"]})
    log.info("%s n = %d: k %.6g vs FEM %.6g m^2 (%+.3f%%; vs FEM on the lattice staircase "
             "%.6g m^2: %+.3f%%), profile L2 mid %.3f%%, outlet %.3f%%, %.1f s", fem["cell"],
             sph["resolution"], sph["k_darcy"], fem["fem"]["k_darcy"], 100 * k_diff,
             lattice["k_darcy"], 100 * k_diff_lattice, 100 * errors["mid"],
             100 * errors["outlet"], sph["wall_s"])
chosen = by_resolution[smk.params.resolution]
sph_keys = ("resolution", "u_superficial", "u_intrinsic", "k_darcy", "steps", "wall_s", "dt",
            "scatter", "standard_error", "average_time", "steady_time", "particles", "sound_speed", "max_density_deviation",
            "particle_steps_per_s", "compile_s", "threads", "scheme_name")
record = {
    "cell": fem["cell"], "porosity": fem["porosity"], "body_force": fem["body_force"],
    "reynolds": fem["reynolds"], "reynolds_length": fem["reynolds_length"],
    "sph": {k: chosen["sph"][k] for k in sph_keys if k in chosen["sph"]},
    "fem": fem["fem"],
    "k_rel_diff": chosen["k_rel_diff"],
    "k_rel_diff_navier_stokes": chosen["k_rel_diff_navier_stokes"],
    "k_rel_diff_lattice": chosen["k_rel_diff_lattice"],
    "k_fem_lattice": chosen["k_fem_lattice"],
    "profile_l2_rel_error": chosen["profile_l2_rel_error"],
    "resolutions": sorted(rows, key=lambda r: r["resolution"]),
}
# the SPH ladder's observed order and extrapolated k, against the FEM with inertia
ladder_rows = record["resolutions"]
record["ladder"] = ladder.extrapolate([r["resolution"] for r in ladder_rows],
                                      [r["k_sph"] for r in ladder_rows],
                                      [r["k_sph"] * r["standard_error"] for r in ladder_rows])
if record["ladder"]["asymptotic"]:
    k_ext = record["ladder"]["extrapolated"]
    record["ladder"]["k_rel_diff_navier_stokes"] = k_ext / fem["fem"]["k_navier_stokes"] - 1.0
    record["ladder"]["fem_within_error"] = (abs(k_ext - fem["fem"]["k_navier_stokes"])
                                            <= record["ladder"]["error_estimate"])
log.info("%s SPH ladder: %s", fem["cell"], record["ladder"])
# the same cell at a larger h / dx, against the same FEM
record["smoothing_check"] = []
for path in smk.input.smoothing_check:
    run = io.read_json(path)
    check = {"resolution": run["resolution"],
             "smoothing_length_ratio": run["smoothing_length_ratio"],
             "k_sph": run["k_darcy"],
             "k_rel_diff": (run["k_darcy"] - fem["fem"]["k_darcy"]) / fem["fem"]["k_darcy"],
             "scatter": run["scatter"], "steady_time": run["steady_time"], "steps": run["steps"],
             "wall_s": run["wall_s"], "particles": run["particles"]}
    record["smoothing_check"].append(check)
    log.info("%s n = %d at h = %g dx: k %.6g m^2 (%+.3f%% against FEM), %.1f s", fem["cell"],
             check["resolution"], check["smoothing_length_ratio"], check["k_sph"],
             100 * check["k_rel_diff"], check["wall_s"])
record["smoothing_check"].sort(key=lambda c: c["resolution"])
io.write_dataframe(smk.output.table, pd.DataFrame(record["resolutions"]))
io.write_json(smk.output.record, record)
