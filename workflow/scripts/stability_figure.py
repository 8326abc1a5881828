"""Snakemake job: stability map per parameter: error of stable runs, unstable runs marked."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from porescale import jobs  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
table = pd.read_csv(smk.input.table)
title = smk.params.get("title", "Stability of the SPH scheme, Poiseuille channel (each "
                       "parameter varied alone)")
ylabel = smk.params.get("ylabel", "steady L2 error [-]")
if "error" not in table:
    table["error"] = np.nan
import textwrap  # noqa: E402

# switches (0 = off, 1 = on) and the single long run share one categorical panel; every numeric
# sweep gets its own
CATEGORICAL = ("artificial_stress", "xsph", "wall_repulsion", "transport_velocity",
               "long_run")
# a sweep repeated on another scene (the viscous check) is a panel of its own, titled by
# the scene's label
if "label" in table:
    table["parameter"] = [q if pd.isna(label) else f"{q}\n{label}"
                          for q, label in zip(table["parameter"], table["label"])]
params = list(dict.fromkeys(table["parameter"]))
numeric = [q for q in params if q not in CATEGORICAL]
variants = [q for q in params if q in CATEGORICAL]
panels = numeric + (["variants"] if variants else [])
ncol = 3
nrow = (len(panels) + ncol - 1) // ncol
fig, axes = plt.subplots(nrow, ncol, figsize=(12, 3.6 * nrow), squeeze=False)
top = 1.0
errors = table["error"][table["stable"].astype(bool)].dropna()
bottom = min(1e-3, 0.5 * errors[errors > 0].min()) if (errors > 0).any() else 1e-3
# the default run (automatic dt, time_step_factor = 1) is the reference in every panel
default = table[(table["parameter"] == "time_step_factor") & (table["value"] == 1.0)]
reference = float(default["error"].iloc[0]) if len(default) else None
for ax in axes.ravel()[len(panels):]:
    ax.set_visible(False)


def variant_label(name, value):
    if name == "long_run":
        return f"{value:g}x long run"
    # the switches toggle a term against the scene's scheme: 0 = off, 1 = on
    return name.replace("_", " ") + {0.0: " off", 1.0: " on"}.get(float(value), f" = {value:g}")


for ax, name in zip(axes.ravel(), panels):
    if name == "variants":
        sub = table[table["parameter"].isin(variants)].reset_index(drop=True)
        x = np.arange(len(sub))
        labels = [variant_label(r["parameter"], r["value"]) for _, r in sub.iterrows()]
    else:
        sub = table[table["parameter"] == name].reset_index(drop=True)
        x = sub["value"].to_numpy(float)
    stable = sub["stable"].to_numpy(bool)
    style = "o" if name == "variants" else "o-"
    ax.semilogy(x[stable], sub["error"][stable], style, color="C0", label="stable: error")
    # stable runs too short to have a steady error (the viscous check) sit on the axis
    unmeasured = stable & sub["error"].isna().to_numpy()
    if unmeasured.any():
        ax.semilogy(x[unmeasured], np.full(unmeasured.sum(), 1.3 * bottom), "o", mfc="none",
                    color="C0", label="stable (no steady error: short run)")
    # a sweep at another resolution has its own default run (factor 1) as reference
    own = sub[(sub["value"] == 1.0) & sub["parameter"].str.contains("\n")]
    ref = float(own["error"].iloc[0]) if len(own) else reference
    if ref is not None and np.isfinite(ref):
        ax.axhline(ref, color="0.4", ls="--", lw=1, label="default settings")
    if (~stable).any():
        ax.semilogy(x[~stable], np.full((~stable).sum(), top), "x", color="C3", ms=9,
                    label="unstable (reason below the mark)")
        # alternate label heights so that neighbouring failures stay readable
        for k, (xv, reason) in enumerate(zip(x[~stable], sub["reason"][~stable])):
            ax.annotate("\n".join(textwrap.wrap(str(reason), 22)), (xv, top), fontsize=6,
                        ha="center", va="top", xytext=(0, -8 - 18 * (k % 2)),
                        textcoords="offset points")
    if name == "variants":
        ax.set_xticks(x, labels, rotation=25, ha="right", fontsize=8)
        ax.set_xlim(-0.5, len(x) - 0.5)
        ax.set_xlabel("scheme variant")
    else:
        ax.set_xlabel(name.replace("_", " "), fontsize=8)
    ax.set_ylabel(ylabel)
    ax.set_ylim(bottom, 2.0)
    ax.grid(which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="best")
fig.suptitle(title, fontsize=10)
fig.tight_layout()
fig.savefig(smk.output.png, dpi=130)
fig.savefig(smk.output.svg)
