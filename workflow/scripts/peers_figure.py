"""Snakemake job: this study's SPH beside PySPH on the same Poiseuille channel: steady-profile
error against wall time, and fluid particle-steps per second per thread count."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from porescale import io, jobs  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
rec = io.read_json(smk.input.record)
names = {"ours": "this study (Numba)", "pysph": f"PySPH {rec['pysph_environment']['pysph']} (TVF)"}
fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
for key, color in (("ours", "C0"), ("pysph", "C3")):
    h = rec["history"][key]
    wall = np.asarray(h["time"]) * h["wall_per_sim_s"]
    ax.semilogy(wall, h["error"], "-", color=color, label=names[key])
for k, th in enumerate(rec["time_to_error"]):
    ax.axhline(th["threshold"], color="0.6", ls=":", lw=0.8,
               label="errors whose wall time is reported" if k == 0 else None)
ax.set_xlabel("wall time on 2 threads (compile excluded) [s]")
ax.set_ylabel("L2 error against the steady series / u_max [-]")
ax.set_title(f"Poiseuille {rec['resolution']} x {rec['resolution']}, same dt and c_s",
             fontsize=10)
ax.grid(alpha=0.3, which="both")
ax.legend(fontsize=8)
threads = [r["threads"] for r in rec["throughput"]]
x = np.arange(len(threads))
for k, (key, color) in enumerate((("ours", "C0"), ("pysph", "C3"))):
    vals = [r[key]["particle_steps_per_s"] for r in rec["throughput"]]
    bx.bar(x + (k - 0.5) * 0.38, vals, 0.38, color=color, label=names[key])
for xi, r in zip(x, rec["throughput"]):
    bx.text(xi, r["ours"]["particle_steps_per_s"], f"{r['ratio']:.1f}x", ha="center",
            va="bottom", fontsize=9)
bx.set_xticks(x, [f"{t} thread{'s' if t > 1 else ''}" for t in threads])
bx.set_ylabel("fluid particle-steps per second [1/s]")
bx.set_title("Throughput (best of repeats, time stepping only)", fontsize=10)
bx.legend(fontsize=8)
bx.grid(alpha=0.3, axis="y")
fig.tight_layout()
fig.savefig(smk.output.png, dpi=130)
fig.savefig(smk.output.svg)
