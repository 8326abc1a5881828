"""Snakemake job: mean velocity against body force on both media with the Darcy fits and
the FEM line (paper figure 7), and the SPH particle fields."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from porescale import io, jobs  # noqa: E402
from porescale.plots import particle_fields, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
names = smk.params.media
records = [io.read_json(p) for p in smk.input.records]

fig, axes = plt.subplots(1, len(names), figsize=(5.4 * len(names), 4.4), squeeze=False)
for ax, name, rec in zip(axes[0], names, records):
    b = np.array(rec["body_forces"])
    s = rec["sph"]
    line = np.linspace(0.0, 1.05 * b.max(), 50)
    ax.plot(b, 1e3 * np.array(s["u_superficial"]), "o", color="C0",
            label="SPH, superficial <u>")
    ax.plot(line, 1e3 * (s["slope"] * line + s["intercept"]), "-", color="C0", lw=1,
            label=f"fit: k = {s['k_darcy']:.3g} m^2, R^2 = {s['r2']:.6f}")
    ax.plot(b, 1e3 * np.array(s["u_intrinsic"]), "s", color="C1", mfc="none",
            label="SPH, intrinsic <u>")
    ax.plot(line, 1e3 * (s["slope_intrinsic"] * line + s["intercept_intrinsic"]), "--",
            color="C1", lw=1, label=f"fit (paper Eq. 11): k = {s['k_eq11']:.3g} m^2")
    ax.plot(line, 1e3 * rec["fem"]["u_superficial"][0] / b[0] * line, "k:",
            label=f"FEM (Stokes), superficial: k = {rec['fem']['k_darcy']:.3g} m^2")
    ax.set_xlabel("body force b [N/kg]")
    ax.set_ylabel("mean velocity [mm/s]")
    ax.set_title(f"{name}: porosity {rec['porosity']:.3f}, SPH - FEM k "
                 f"{100 * rec['k_rel_diff']:+.1f}% (paper k = {rec['k_paper']:.3g} m^2)",
                 fontsize=9)
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
save_figure(fig, smk.output.darcy, smk.output.darcy_svg)

fig = particle_fields(smk.input.particles,
                      [f"{name}: SPH at the lowest body force, end of run" for name in names])
save_figure(fig, smk.output.particles, smk.output.particles_svg)
