"""Figures and figure files of the workflow's plotting jobs (the caller selects matplotlib's
backend before importing this; nothing here is used by the solvers)."""

import matplotlib.pyplot as plt
import numpy as np


def particle_field(fig, ax, path, title):
    """Scatter of the SPH particles in ``path`` (.npz of positions, velocities,
    solid_positions, spacing [m]) coloured by speed [mm/s], solids grey, axes in mm."""
    data = np.load(path)
    speed = np.hypot(*data["velocities"].T)
    # marker area in points^2 scaled so that a 64 x 64 lattice just fills the panel
    size = 4.0 * (float(data["spacing"]) / (1e-3 / 64.0)) ** 2
    sc = ax.scatter(1e3 * data["positions"][:, 0], 1e3 * data["positions"][:, 1],
                    c=1e3 * speed, s=size, cmap="viridis", linewidths=0)
    ax.scatter(1e3 * data["solid_positions"][:, 0], 1e3 * data["solid_positions"][:, 1],
               s=size, color="0.6", linewidths=0, label="solid particles")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(title, fontsize=9)
    fig.colorbar(sc, ax=ax, label="|u| [mm/s]", shrink=0.85)
    ax.legend(fontsize=7, loc="upper right")


def save_figure(fig, png, svg, dpi=130):
    """Write ``fig`` as a PNG at ``dpi`` and as an SVG, laid out tight, and close it."""
    fig.tight_layout()
    fig.savefig(png, dpi=dpi)
    fig.savefig(svg)
    plt.close(fig)


def particle_fields(paths, titles):
    """One panel per SPH particle file (:func:`particle_field`), side by side."""
    fig, axes = plt.subplots(1, len(paths), figsize=(5.2 * len(paths), 4.6), squeeze=False)
    for ax, path, title in zip(axes[0], paths, titles):
        particle_field(fig, ax, path, title)
    return fig


def berea_figure(stats, cell, berea, cell_size, resolution):
    """The Berea model step by step (paper figures 4 and 5): the micro-CT section with the
    window, the window, its smoothed grain fraction, the binarised SPH raster (axes in mm);
    ``stats`` are porescale.media.berea_model's."""
    vox = berea["voxel_size"] * 1e3
    fig, axes = plt.subplots(1, 4, figsize=(16, 4.4))
    c0, r0 = berea["window_origin"]
    n = stats["window_pixels"]
    sec = stats["section"]
    axes[0].imshow(sec, origin="lower", cmap="gray_r",
                   extent=[0, sec.shape[1] * vox, 0, sec.shape[0] * vox])
    axes[0].add_patch(plt.Rectangle((c0 * vox, r0 * vox), n * vox, n * vox, fill=False,
                                    edgecolor="C3", lw=1.5, label=f"{n * vox:.3g} mm window"))
    axes[0].set_title(f"micro-CT section (porosity {stats['section_porosity']:.3f})",
                      fontsize=9)
    axes[0].legend(fontsize=7, loc="upper right")
    ext = [0, n * vox, 0, n * vox]
    axes[1].imshow(stats["window"], origin="lower", cmap="gray_r", extent=ext)
    axes[1].set_title(f"window (porosity {stats['window_porosity']:.3f})", fontsize=9)
    im = axes[2].imshow(stats["smoothed"], origin="lower", cmap="gray_r", extent=ext, vmin=0,
                        vmax=1)
    axes[2].set_title(f"smoothed, Gaussian sigma {1e6 * berea['smoothing_sigma']:.0f} um",
                      fontsize=9)
    fig.colorbar(im, ax=axes[2], shrink=0.8, label="grain fraction [-]")
    px = cell_size / resolution * 1e3
    axes[3].imshow(cell.solid, origin="lower", cmap="gray_r",
                   extent=[-0.5 * px, (resolution - 0.5) * px, -0.5 * px,
                           (resolution - 0.5) * px])
    axes[3].set_title(f"binarised {resolution} x {resolution} (porosity {cell.porosity:.3f}, "
                      f"throat {stats['throat_spacings']:.1f} dx)", fontsize=9)
    for ax in axes:
        ax.set_xlabel("x [mm]")
        ax.set_ylabel("y [mm]")
    fig.suptitle("Berea model: black = grain", fontsize=10)
    return fig


def random_medium_figure(cell, info, cell_size, resolution):
    """The random medium's discs over the SPH lattice's solid points (paper figure 6), axes
    in mm; ``info`` is porescale.media.random_cylinders'."""
    fig, ax = plt.subplots(figsize=(5.2, 4.8))
    side = cell_size * 1e3
    ax.imshow(info["raster"], origin="lower", cmap="Greys", alpha=0.35,
              extent=[0, side, 0, side])
    for s in cell.all_images(margin=0.0):
        ax.add_patch(plt.Circle((s.cx * 1e3, s.cy * 1e3), s.radius * 1e3, fill=False,
                                color="C0"))
    ax.set_xlim(0, side)
    ax.set_ylim(0, side)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"random medium: {info['discs']} discs, d = {1e3 * info['diameter']:.3f} mm, "
                 f"porosity {cell.porosity:.3f}\n(grey: the {resolution} x {resolution} SPH "
                 f"lattice's solid points)", fontsize=9)
    return fig


PREVIOUS_STUDY_COLUMNS = ("case", "method", "label", "error", "wall_s", "settings")


def previous_study_points(path, cases):
    """The SPH rows of a previous study's run-time-against-error table (the CSV that
    workflow/scripts/runtime_vs_error.py writes) for the given cases; a table without its
    columns is refused, naming them."""
    import pandas as pd

    table = pd.read_csv(path)
    missing = [c for c in PREVIOUS_STUDY_COLUMNS if c not in table.columns]
    if missing:
        raise ValueError(f"benchmark.previous_study.table = {path!r} is not allowed: it lacks "
                         f"the columns {missing}; allowed: a results/benchmark/"
                         f"runtime_vs_error.csv of this workflow")
    return table[(table["method"] == "sph") & table["case"].isin(cases)]


def draw_previous_study(ax, points, label):
    """A previous study's SPH points [s, 1] in grey, one dotted line per settings group,
    with their labels, beside the current ones on ``ax``."""
    first = True
    for _, group in points.groupby("settings", sort=False):
        style = ":" if len(group) > 1 else ""
        ax.loglog(group["wall_s"], group["error"], "o" + style, color="0.6", mfc="none",
                  label=f"SPH, {label}" if first else None)
        first = False
        for _, row in group.iterrows():
            ax.annotate(row["label"], (row["wall_s"], row["error"]), fontsize=5, color="0.5",
                        xytext=(3, -7), textcoords="offset points")


def square_array_sph_figure(rows):
    """SPH - FEM [%] against solid fraction on the square-array sweep, one line per
    resolution: against the FEM with inertia (solid) and Stokes (dashed), the standard error
    as error bars; refused rungs marked on the axis. Right: the FEM's inertial correction
    k_NS / k_Stokes - 1 [%] and the pore Reynolds number."""
    fig, (ax, ax_fem) = plt.subplots(1, 2, figsize=(11, 4.2),
                                     gridspec_kw={"width_ratios": [1.6, 1]})
    resolutions = sorted({r["resolution"] for r in rows})
    for k, n in enumerate(resolutions):
        run = [r for r in rows if r["resolution"] == n and not r["refused"]]
        refused = [r for r in rows if r["resolution"] == n and r["refused"]]
        color = f"C{k}"
        c = [r["solid_fraction"] for r in run]
        ax.errorbar(c, [100 * r["k_rel_diff_navier_stokes"] for r in run],
                    yerr=[100 * r["standard_error"] for r in run], fmt="o-", color=color,
                    capsize=3, label=f"SPH {n} across vs FEM with inertia")
        ax.plot(c, [100 * r["k_rel_diff_stokes"] for r in run], "s--", color=color, mfc="none",
                label=f"SPH {n} across vs Stokes FEM")
        if refused:
            ax.plot([r["solid_fraction"] for r in refused], [0.0] * len(refused), "x",
                    color=color, ms=9, label=f"{n} across refused (gap too narrow)")
    ax.axhline(0.0, color="k", lw=0.8, label="FEM reference")
    ax.set_xlabel("solid fraction c [-]")
    ax.set_ylabel("k_SPH / k_FEM - 1 [%]")
    ax.set_title("SPH against FEM on square arrays of cylinders", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    fem = {r["solid_fraction"]: r for r in rows}
    c = sorted(fem)
    ax_fem.plot(c, [100 * fem[x]["inertia_rel_diff"] for x in c], "^-", color="C2",
                label="FEM: k with inertia / Stokes k - 1")
    ax_fem.set_xlabel("solid fraction c [-]")
    ax_fem.set_ylabel("inertial correction [%]")
    ax_fem.grid(alpha=0.3)
    ax_re = ax_fem.twinx()
    ax_re.semilogy(c, [fem[x]["reynolds"] for x in c], "v:", color="C3",
                   label="pore Reynolds number")
    ax_re.set_ylabel("pore Reynolds number u_intrinsic gap / nu [-]")
    lines = ax_fem.get_lines() + ax_re.get_lines()
    ax_fem.legend(lines, [line.get_label() for line in lines], fontsize=7)
    ax_fem.set_title("inertia at the cells' body force (FEM)", fontsize=10)
    return fig


def sample_geometry_figure(cell, record, resolution):
    """A user's sample as the SPH lattice of its first resolution sees it (solid black,
    flow along x; axes in mm), with its checks in the title."""
    from .samples import lattice_solid
    solid = lattice_solid(cell, resolution)
    fig, ax = plt.subplots(figsize=(5.6, 5.0 * cell.ly / cell.lx + 0.6))
    ax.imshow(solid, origin="lower", cmap="gray_r", interpolation="nearest",
              extent=[0, 1e3 * cell.lx, 0, 1e3 * cell.ly])
    ax.annotate("", xy=(0.95, 1.03), xytext=(0.75, 1.03), xycoords="axes fraction",
                arrowprops={"arrowstyle": "->", "color": "C3"})
    ax.text(0.74, 1.03, "flow (sample's " + record["flow_direction"] + ")",
            transform=ax.transAxes, ha="right", va="center", fontsize=8, color="C3")
    ax.set_xlabel("x along the flow [mm]")
    ax.set_ylabel("y [mm]")
    throat = record["throat_spacings"][str(resolution)]
    ax.set_title(f"{record['name']} ({record['kind']}): porosity {record['porosity']:.4f}, "
                 f"{solid.shape[1]} x {solid.shape[0]} lattice,\nnarrowest throat "
                 f"{throat:.1f} spacings", fontsize=9, pad=16)
    return fig


def sample_figure(record, particles_path, name):
    """A user's sample, SPH against FEM: the mean velocity against the body force (SPH with
    its fit, the Stokes FEM line, FEM with inertia at each force), k against the SPH
    resolution beside the FEM's, and the SPH speed field at the first force."""
    fig, axes = plt.subplots(1, 3, figsize=(16, 4.6))
    s, f = record["sph"], record["fem"]
    b = np.array(record["body_forces"])
    line = np.linspace(0.0, 1.05 * b.max(), 50)
    nu_u = np.array(s["u_superficial"]) / np.array(s["k_per_force"])   # b / nu per force
    u_per_k = nu_u[0] / b[0]                                            # 1 / nu
    ax = axes[0]
    ax.errorbar(b, 1e3 * np.array(s["u_superficial"]),
                yerr=1e3 * np.array(s["standard_errors"]) * np.array(s["u_superficial"]),
                fmt="o", color="C0", label=f"SPH, {s['resolution']} across")
    ax.plot(line, 1e3 * (s["slope"] * line + s["intercept"]), "-", color="C0", lw=1,
            label=f"SPH fit: k = {s['k_darcy']:.4g} m^2, R^2 = {s['r2']:.5f}")
    ax.plot(line, 1e3 * f["k_darcy"] * u_per_k * line, "k:",
            label=f"FEM Stokes (extrapolated): k = {f['k_darcy']:.4g} m^2")
    ax.plot(b, 1e3 * np.array(f["k_navier_stokes"]) * u_per_k * b, "kx",
            label="FEM Navier-Stokes at each b")
    ax.set_xlabel("body force b [N/kg]")
    ax.set_ylabel("superficial velocity U [mm/s]")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(f"{name}: SPH - FEM {100 * record['k_rel_diff']:+.2f}% (Stokes)", fontsize=9)
    ax = axes[1]
    check = record["resolution_check"]
    n = np.array([c["resolution"] for c in check])
    k = np.array([c["k_darcy"] for c in check])
    err = np.array([c["standard_error"] for c in check]) * k
    ax.errorbar(n, k, yerr=err, fmt="o-", color="C0",
                label=f"SPH at b = {check[0]['body_force']:g} N/kg")
    ax.axhline(f["k_darcy"], color="k", ls=":", label="FEM Stokes, extrapolated")
    ax.axhspan(f["k_darcy"] - f["extrapolation_error"], f["k_darcy"] + f["extrapolation_error"],
               color="0.85", label="FEM extrapolation error")
    ax.axhline(f["k_navier_stokes"][0], color="k", ls="--", lw=1,
               label=f"FEM Navier-Stokes at b = {b[0]:g} N/kg")
    if "k_pixels" in f:
        ax.axhline(f["k_pixels"], color="C3", ls="-.", lw=1,
                   label=("FEM on the image's pixel staircase" if "k_pixels_ladder" in f
                          else f"FEM on the {s['resolution']}-across raster's staircase"))
    ax.set_xscale("log", base=2)
    ax.set_xticks(n, [str(v) for v in n])
    ax.set_xlabel("SPH particles across the flow direction")
    ax.set_ylabel("k [m^2]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("k against the SPH resolution", fontsize=9)
    particle_field(fig, axes[2], particles_path,
                   f"SPH speed at b = {b[0]:g} N/kg, end of run")
    return fig
