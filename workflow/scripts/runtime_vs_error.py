"""Snakemake job: run time against error for every case, SPH and FEM on the same axes.

Channels: SPH at each resolution (steady L2 error against the series solution; run time
without JIT), the paper's own settings (fixed dt = 1e-4 s, a fixed number of steps), and
femref (max error against the exact profile). Cells: the FEM ladder (|k - k_ext| / k_ext
against mesh + assembly + solve time) and SPH at each resolution (|k_SPH - k_FEM| / k_FEM
against run time to steady state plus the averaging time). A previous study's SPH points
(benchmark.previous_study), where given, are drawn in grey beside them.
"""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from porescale import io, jobs, plots  # noqa: E402

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
rows = []
for path in smk.input.convergence:
    c = io.read_json(path)
    for res, err, wall, steps in zip(c["resolutions"], c["l2_rel_error_steady"], c["wall_s"],
                                     c["steps"]):
        rows.append({"case": c["flow"], "method": "sph", "label": f"{res} across",
                     "resolution": res, "error": err,
                     "error_kind": "steady l2_rel_error vs series solution", "wall_s": wall,
                     "steps": steps, "settings": "study scheme, adaptive dt, steady stop"})
for path in smk.input.fixed_steps:
    r = io.read_json(path)
    rows.append({"case": r["flow"], "method": "sph",
                 "label": f"{r['resolution']} across, paper settings",
                 "resolution": r["resolution"], "error": r["l2_rel_error"][-1],
                 "error_kind": "steady l2_rel_error vs series solution",
                 "wall_s": r["wall_s"], "steps": r["steps"],
                 "settings": f"paper scheme, dt = {r['dt']:g} s, {r['steps']} steps"})
fem_channel = io.read_json(smk.input.fem_channel)
for flow in smk.params.flows:
    f = fem_channel[flow]
    rows.append({"case": flow, "method": "fem", "label": f"{f['dofs']} DOFs",
                 "resolution": f["dofs"], "error": max(f["max_rel_error"], 1e-16),
                 "error_kind": "max_rel_error vs exact profile (P2 is exact)",
                 "wall_s": f["wall_s"], "steps": 0, "settings": "femref, Stokes"})
for name, path in zip(smk.params.cells, smk.input.fem_ladders):
    lv = pd.read_csv(path)
    for row in lv.to_dict("records"):
        if row["k_rel_error"] <= 0:
            continue   # the reference level itself
        rows.append({"case": f"{name}_cell", "method": "fem",
                     "label": f"L{int(row['level'])}: {int(row['dofs'])} DOFs",
                 "resolution": int(row["dofs"]),
                     "error": row["k_rel_error"],
                     "error_kind": "|k - k_extrapolated| / k_extrapolated",
                     "wall_s": row["wall_s"], "steps": 0,
                     "settings": "femref mesh ladder"})
for name, path in zip(smk.params.cells, smk.input.sph_cells):
    for row in pd.read_csv(path).to_dict("records"):
        rows.append({"case": f"{name}_cell", "method": "sph",
                     "label": f"{int(row['resolution'])} across",
                     "resolution": int(row["resolution"]), "error": abs(row["k_rel_diff"]),
                     "error_kind": "|k_SPH - k_FEM| / k_FEM",
                     "wall_s": row["wall_s"], "steps": int(row["steps"]),
                     "settings": "study scheme, adaptive dt, steady stop + averaging"})
table = pd.DataFrame(rows)
io.write_dataframe(smk.output.table, table)
previous = (plots.previous_study_points(smk.input.previous[0], set(table["case"]))
            if smk.input.get("previous") else None)

cases = list(dict.fromkeys(table["case"]))
ncol = 2
nrow = (len(cases) + ncol - 1) // ncol
fig, axes = plt.subplots(nrow, ncol, figsize=(11, 4.2 * nrow), squeeze=False)
for ax in axes.ravel()[len(cases):]:
    ax.set_visible(False)
for ax, case in zip(axes.ravel(), cases):
    sub = table[table["case"] == case]
    for (method, settings), grp in sub.groupby(["method", "settings"], sort=False):
        marker = "o-" if method == "sph" and "adaptive" in settings else (
            "s" if method == "sph" else "^-")
        ax.loglog(grp["wall_s"], grp["error"], marker, mfc="none",
                  label=f"{method.upper()}: {settings}")
        for _, r in grp.iterrows():
            ax.annotate(r["label"], (r["wall_s"], r["error"]), fontsize=6,
                        xytext=(3, 3), textcoords="offset points")
    if previous is not None:
        plots.draw_previous_study(ax, previous[previous["case"] == case],
                                  smk.params.previous_label)
    ax.set_xlabel("wall time [s] (JIT excluded)")
    ax.set_ylabel("relative error [-]")
    ax.set_title(case.replace("_", " "), fontsize=10)
    ax.grid(which="both", alpha=0.3)
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.yaxis.set_minor_formatter(NullFormatter())
    ax.legend(fontsize=7, loc="best")
fig.suptitle("Run time against error, SPH and FEM: channels against the series solution, "
             "cells' k against the converged FEM (SPH) or the extrapolated k (FEM ladder)",
             fontsize=10)
fig.tight_layout()
fig.savefig(smk.output.png, dpi=130)
fig.savefig(smk.output.svg)
log.info("%d points", len(table))
