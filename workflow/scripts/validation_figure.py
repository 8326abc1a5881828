"""Snakemake job: paper figures 1 and 2, SPH profiles (markers) beside the series (lines)."""

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from porescale import io, jobs  # noqa: E402
from porescale.validation import exact_profile  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
flow = smk.wildcards.flow
fig, axes = plt.subplots(1, len(smk.params.schemes), figsize=(11, 4.2), sharey=True)
for ax, scheme, prof_path, rec_path in zip(np.atleast_1d(axes), smk.params.schemes,
                                           smk.input.profiles, smk.input.records):
    prof, rec = pd.read_csv(prof_path), io.read_json(rec_path)
    fluid = {"kinematic_viscosity": smk.config["fluid"]["kinematic_viscosity"]}
    width = smk.config["validation"]["width"]
    flow_params = smk.config["validation"][flow]
    y_fine = np.linspace(0.0, width, 201)
    for k, (label, group) in enumerate(prof.groupby("time", sort=False)):
        t = math.inf if label == "steady" else float(label)
        colour = f"C{k}"
        name = "steady" if label == "steady" else f"t = {t:g} s"
        ax.plot(1e3 * y_fine, 1e3 * exact_profile(flow, y_fine, t, width, fluid, flow_params),
                color=colour, lw=1.2, label=f"series, {name}")
        ax.plot(1e3 * group["y"], 1e3 * group["u_sph"], "o", ms=3.5, mfc="none",
                color=colour, label=f"SPH, {name}")
    i = rec["times"].index("steady")
    ax.set_title(f"{scheme} scheme, {rec['resolution']} across: steady L2 "
                 f"{100 * rec['l2_rel_error'][i]:.2f}%", fontsize=10)
    ax.set_xlabel("y [mm]")
    ax.grid(alpha=0.3)
np.atleast_1d(axes)[0].set_ylabel("u_x [mm/s]")
np.atleast_1d(axes)[0].legend(fontsize=7, loc="best")
fig.suptitle(f"{flow.capitalize()} start-up flow in a 1 mm channel: SPH vs series solution")
fig.tight_layout()
fig.savefig(smk.output.png, dpi=130)
fig.savefig(smk.output.svg)
