"""Snakemake job: figures of SPH against FEM on the regular cells (paper figure 3), the
resolution study, and the particle fields."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from porescale import io, jobs  # noqa: E402
from porescale.plots import particle_fields, save_figure  # noqa: E402

smk = snakemake  # noqa: F821
jobs.setup_logging(smk.log[0])
cells, n = smk.params.cells, smk.params.resolution
records = [io.read_json(p) for p in smk.input.records]

fig, axes = plt.subplots(len(cells), 2, figsize=(10, 4.0 * len(cells)), squeeze=False)
for row, (name, rec, fem_path, sph_path) in enumerate(zip(cells, records,
                                                         smk.input.fem_profiles,
                                                         smk.input.sph_profiles)):
    fem, sph = pd.read_csv(fem_path), pd.read_csv(sph_path)
    for col, (line, label) in enumerate((("mid", "x = L/2"), ("outlet", "x = L (outlet)"))):
        ax = axes[row, col]
        ax.plot(1e3 * fem["y"], 1e3 * fem[f"u_{line}"], "k-", lw=1.5,
                label="FEM (Taylor-Hood, converged)")
        stride = max(1, len(sph) // 40)
        ax.plot(1e3 * sph["y"][::stride], 1e3 * sph[f"u_{line}"][::stride], "o", ms=4,
                mfc="none", color="C3", label=f"SPH {n} x {n}")
        err = rec["profile_l2_rel_error"][line]
        ax.set_title(f"{name} cell, u_x(y) on {label}: L2 difference {100 * err:.2f}%",
                     fontsize=9)
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("u_x [mm/s]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
save_figure(fig, smk.output.profiles, smk.output.profiles_svg)

fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4.2))
for k, (name, rec) in enumerate(zip(cells, records)):
    res = pd.DataFrame(rec["resolutions"])
    ax.loglog(res["resolution"], 100 * res["k_rel_diff"].abs(), "o-", color=f"C{k}",
              label=f"{name}: |k_SPH - k_FEM| / k_FEM")
    ax.loglog(res["resolution"], 100 * res["k_rel_diff_lattice"].abs(), "s--", color=f"C{k}",
              mfc="none", label=f"{name}: vs FEM on the lattice staircase")
    ax.loglog(res["resolution"], 100 * res["scatter"], ":", color=f"C{k}",
              label=f"{name}: time scatter of <u>")
    if rec.get("smoothing_check"):
        chk = pd.DataFrame(rec["smoothing_check"])
        ratio = chk["smoothing_length_ratio"].iloc[0]
        ax.loglog(chk["resolution"], 100 * chk["k_rel_diff"].abs(), "^-.", color=f"C{k}",
                  label=f"{name}: |k_SPH - k_FEM| / k_FEM at h = {ratio:g} dx")
    ax2.loglog(res["resolution"], 100 * res["profile_l2_mid"], "o-", color=f"C{k}",
               label=f"{name}, x = L/2")
    ax2.loglog(res["resolution"], 100 * res["profile_l2_outlet"], "s--", color=f"C{k}",
               label=f"{name}, x = L")
target = 100 * smk.params.target       # the project's target, a fraction in the config
for a in (ax, ax2):
    a.axhline(target, color="0.4", ls="--", lw=1, label=f"{target:g}% target")
for a, title in ((ax, "Permeability, SPH against FEM"),
                 (ax2, "Velocity profiles, SPH against FEM (L2)")):
    a.set_xlabel("SPH particles across the cell")
    a.set_ylabel("difference [%]")
    a.set_title(title, fontsize=10)
    a.grid(which="both", alpha=0.3)
    a.legend(fontsize=7)
save_figure(fig, smk.output.convergence, smk.output.convergence_svg)

fig = particle_fields(smk.input.particles,
                      [f"{name} cell, SPH {n} x {n} at the end of the run" for name in cells])
save_figure(fig, smk.output.particles, smk.output.particles_svg)
