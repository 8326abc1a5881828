"""Snakemake job: self-contained HTML report (figures embedded as base64, no external assets)
built from results/summary.json, the figure files and the effective configuration; every
number in its words is read from those."""

import base64
import html
from pathlib import Path

import pandas as pd
import yaml

from porescale import io, jobs
from porescale.config import scheme

STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
         "table{border-collapse:collapse;margin:1em 0;font-size:13px}"
         "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
         "th{background:#eee}img{max-width:100%}figure{margin:1em 0}"
         "figcaption{font-size:13px;color:#555}pre{background:#f6f6f6;padding:1em;"
         "font-size:12px;overflow-x:auto}")

RERUN = ("bash workflow/run.sh reproduce      # everything\n"
         ".venv/bin/snakemake --cores 2 validation   # channel validation only\n"
         ".venv/bin/snakemake --cores 2 cells        # SPH vs FEM on the regular cells\n"
         ".venv/bin/snakemake --cores 2 media        # Berea, random medium, Darcy sweep\n"
         ".venv/bin/snakemake --cores 2 stability    # stability sweeps\n"
         ".venv/bin/snakemake --cores 2 --forcerun report   # rebuild this report")


def pct(x, digits=3, sign=""):
    return f"{100 * x:{sign}.{digits}f}%"


def num(x, digits=4):
    return f"{x:.{digits}g}"


def table(header, rows):
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure(path, caption):
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def figures_html(figures, captions):
    """The figures named in ``captions`` ({file stem: caption}) that were made, in order."""
    return "".join(figure(figures[n], c) for n, c in captions.items() if n in figures)


def time_step_words(sph):
    """How a scheme (an sph section) chooses its time step."""
    ts = sph["time_step"]
    return f"dt = {ts['fixed']:g} s" if ts["mode"] == "fixed" else "the automatic time step"


def validation_section(summary, config, figures):
    val = summary["validation"]
    rows = []
    for name in ("poiseuille", "couette", "poiseuille_paper", "couette_paper"):
        if name not in val:
            continue
        e = val[name]
        for t, l2, mx in zip(e["times"], e["l2_rel_error"], e["max_rel_error"]):
            rows.append([name, e["resolution"], t if t == "steady" else f"{t:g} s", pct(l2),
                         pct(mx), e["steps"], num(e["dt"]), num(e["sound_speed"]),
                         num(e["steady_time"]) if e.get("steady_time") else "-",
                         f"{e['wall_s']:.2f}", f"{e['compile_s']:.2f}"])
    paper = scheme(config, "paper", "channel")
    study = scheme(config, config["study_scheme"], "channel")
    return (
        "<h2>Channel validation (paper figures 1 and 2)</h2>"
        "<p>Errors against the series solutions: relative L2 = ||u_sph - u_exact||_2 / "
        "(sqrt(N) max|u_exact(steady)|), relative max = max|u_sph - u_exact| / "
        "max|u_exact(steady)|, over all fluid particles. The <em>paper</em> scheme uses the "
        f"viscosity softening {paper['viscosity_softening']:g} h^2 and "
        f"{time_step_words(paper)}; the study scheme uses "
        f"{study['viscosity_softening']:g} h^2 and {time_step_words(study)}.</p>"
        + table(["case", "across", "time", "L2 error", "max error", "steps", "dt [s]",
                 "c_s [m/s]", "steady at [s]", "wall [s]", "JIT [s]"], rows)
        + figures_html(figures, {f"{flow}_profiles": f"{flow}: SPH (markers) vs series (lines)"
                                 for flow in ("poiseuille", "couette")}))


def convergence_section(summary, figures):
    rows = []
    for flow, c in summary["validation"].get("convergence", {}).items():
        for k, (res, l2) in enumerate(zip(c["resolutions"], c["l2_rel_error_steady"])):
            order = f"{c['observed_order_pairwise'][k - 1]:.2f}" if k else "-"
            rows.append([flow, res, pct(c["l2_rel_error_at_stop"][k]), order, pct(l2),
                         f"{c['stop_time'][k]:.2f}", f"{c['wall_s'][k]:.2f}", c["steps"][k]])
    if not rows:
        return ""
    return ("<h2>Resolution check</h2><p>Study scheme. The observed order is measured on the "
            "error against the series at the stop time (the discretisation error); the steady "
            "error also holds the start-up remainder left when the steady criterion stops the "
            "run.</p>"
            + table(["flow", "across", "L2 vs series at stop", "observed order",
                     "L2 vs steady", "stop time [s]", "wall [s]", "steps"], rows)
            + figures_html(figures, {"channel_convergence": "steady error vs resolution"}))


def fem_cell_row(name, cell):
    f = cell["fem"]
    return [name, f"{cell['porosity']:.5f}", f"{cell['reynolds']:.3g}", f["dofs"],
            f"{f['h_min']:.3g}", num(f["u_superficial"]), num(f["u_intrinsic"]),
            num(f["k_darcy"], 6), num(f["k_extrapolated"], 6), pct(f["k_rel_error"]),
            num(f["k_navier_stokes"], 6), pct(f["k_navier_stokes_rel_diff"], sign="+"),
            f"{f['mesh_s']:.2f} / {f['assembly_s']:.2f} / {f['solve_s']:.2f}"]


def fem_cells_section(summary, config, figures):
    cells = summary.get("cells", {})
    if not cells:
        return ""
    rows = [fem_cell_row(name, c) for name, c in cells.items()]
    checks = summary.get("fem_checks", {})
    sq_rows = [[f"{r['solid_fraction']:g}", num(r["k_over_L2"], 6), num(r["drag"], 6),
                num(r["reference_drag"], 6), pct(r["drag_rel_diff"], sign="+"), r["dofs"]]
               for r in checks.get("square_array", {}).get("points", [])]
    ch = checks.get("channel", {})
    forces = sorted({c["body_force"] for c in cells.values()})
    meshes = "curved quadratic" if config["fem"]["order"] == 2 else "straight-sided linear"
    accept = config["fem"]["accept_rel_error"]
    return (
        "<h2>FEM reference on the regular cells</h2><p>Taylor-Hood P2/P1 on "
        f"{meshes} gmsh meshes, periodic in x and y, b = "
        f"{', '.join(f'{b:g}' for b in forces)} N/kg. k_darcy = nu U / b with U the "
        "superficial velocity; the workflow level is the coarsest whose k and profiles are "
        f"within {100 * accept:g}% of the extrapolated value and the finest level. Re = "
        "u_intrinsic g / nu with g the narrowest gap.</p>"
        + table(["cell", "porosity", "Re", "DOFs", "h_min [m]", "U [m/s]", "u_intr [m/s]",
                 "k [m^2]", "k extrapolated [m^2]", "k error", "k Navier-Stokes [m^2]",
                 "NS - Stokes", "mesh / assembly / solve [s]"], rows)
        + figures_html(figures, {"fem_profiles": "FEM u_x(y) on x = L/2 and x = L",
                                 "fem_convergence": "FEM mesh convergence of k"})
        + (f"<p>Channel check: Poiseuille max relative error "
           f"{ch['poiseuille']['max_rel_error']:.2e}, Couette "
           f"{ch['couette']['max_rel_error']:.2e} (P2 is exact for both).</p>" if ch else "")
        + "<h3>Square arrays of cylinders vs Sangani &amp; Acrivos (1982)</h3>"
        + table(["solid fraction", "k / L^2", "F/(mu U) femref", "F/(mu U) published",
                 "difference", "DOFs"], sq_rows)
        + figures_html(figures, {"fem_square_array": "square-array drag vs Sangani & Acrivos"}))


def smoothing_table(cells):
    """The cells' runs at a larger h / dx (cells.sph.smoothing_check), if any."""
    rows = [[name, c["resolution"], f"{c['smoothing_length_ratio']:g}", num(c["k_sph"], 6),
             pct(c["k_rel_diff"], 2, "+"), pct(c["scatter"], 2), f"{c['steady_time']:.2f}",
             c["steps"], f"{c['wall_s']:.1f}"]
            for name, cell in cells.items() for c in cell.get("smoothing_check", [])]
    if not rows:
        return ""
    return ("<p>Smoothing-length check: the same runs at a larger h / dx, against the same "
            "FEM. SPH's operators at a fixed h / dx keep an error of their own as dx -> 0; "
            "a larger h / dx makes it smaller.</p>"
            + table(["cell", "across", "h / dx", "k SPH [m^2]", "k difference", "scatter",
                     "steady at [s]", "steps", "wall [s]"], rows))


def scheme_words(sph):
    """The terms of a cell scheme (an sph section) that the SPH-against-FEM text names."""
    words = [f"{sph['density']} density"]
    if sph["transport_velocity"]["enabled"]:
        words.append("transport velocity (Adami et al. 2013)")
    mode = sph["no_slip"]["mode"]
    no_slip = (f"solid skeleton particles with the no-slip extrapolated from the fluid "
               f"through zero at the true surface (sph.no_slip; mode {mode}")
    if mode == "quadratic":
        no_slip += ": a parabola in the wall distance, exact for a parabolic profile"
    return ", ".join(words + [no_slip + ")"])


def sph_cells_section(summary, config, figures):
    cells = summary.get("cells", {})
    if not cells or not all("sph" in c for c in cells.values()):
        return ""
    rows = [[name, r["resolution"], r["particles"], num(r["k_sph"], 6), num(r["k_fem"], 6),
             pct(r["k_rel_diff"], 2, "+"), num(r["k_fem_lattice"], 6),
             pct(r["k_rel_diff_lattice"], 2, "+"), pct(r["scatter"], 2),
             pct(r["standard_error"]), pct(r["profile_l2_mid"], 2),
             pct(r["profile_l2_outlet"], 2), f"{r['steady_time']:.2f}",
             f"{r['average_time']:.2f}", r["steps"], f"{r['wall_s']:.1f}"]
            for name, c in cells.items() for r in c["resolutions"]]
    scheme_name = next(iter(cells.values()))["sph"].get("scheme_name", config["study_scheme"])
    return (
        "<h2>SPH against FEM on the regular cells (paper figure 3)</h2><p>SPH scheme "
        f"<code>{html.escape(scheme_name)}</code>: "
        f"{scheme_words(scheme(config, scheme_name))}. Each run goes to steady state and is "
        "then averaged; k = nu U / b with U the superficial velocity. Profile differences are "
        "||u_SPH - u_FEM||_2 / ||u_FEM||_2 over the line's points. Scatter: the relative "
        "standard deviation of the mean velocity over the averaging time; standard error: "
        "that of its time average (the averaging stops once it is below "
        "cells.sph.average_tolerance, or at cells.sph.average_time). FEM on the lattice "
        "staircase: the same solver on the solid as the SPH lattice sees it (its points "
        "inside the obstacle, as pixels); the difference to it is the error of the SPH "
        "scheme without the staircase error of the particle geometry (zero for the square, "
        "whose sides lie between lattice rows).</p>"
        + table(["cell", "across", "fluid particles", "k SPH [m^2]", "k FEM [m^2]",
                 "k difference", "k FEM, lattice staircase [m^2]", "difference to it",
                 "scatter", "standard error of k", "L2 x = L/2", "L2 x = L",
                 "steady at [s]", "averaged for [s]", "steps", "wall [s]"], rows)
        + smoothing_table(cells)
        + figures_html(figures, {
            "cells_profiles": "SPH vs FEM u_x(y) (paper figure 3)",
            "cells_convergence": "SPH - FEM differences against resolution",
            "cells_particles": "SPH particle fields"}))


def berea_fem_words(media, resolution):
    """How the Berea model's FEM reference was made, from its raster ladder."""
    fem = media.get("berea", {}).get("fem", {})
    if "rasters" not in fem:
        return ""
    finer = " and ".join(f"{n / resolution:g}x" for n in fem["rasters"][1:])
    staircase = fem["k_pixels"] / fem["k_darcy"] - 1.0
    return ("; for the Berea model the smoothed field thresholded on the SPH raster and on "
            f"{finer} finer ones, extrapolated to the smooth iso-line the lattice samples (the "
            "pixel image alone is shown beside it: its staircase changes k by "
            f"{pct(staircase, 0, '+')} at {fem['rasters'][0]} pixels)")


def darcy_row(name, medium):
    m, s = medium, medium["sph"]
    return [name, f"{m['porosity']:.4f}", f"{m['throat_spacings']:.1f}", num(s["k_darcy"], 5),
            f"{s['r2']:.6f}", num(s["intercept"], 3), num(s["k_eq11"], 5),
            num(m["fem"]["k_darcy"], 5), pct(m["k_rel_diff"], 2, "+"),
            num(m["fem"]["k_pixels"], 5) if "k_pixels" in m["fem"] else "-",
            pct(m["k_rel_diff_pixels"], 2, "+") if "k_rel_diff_pixels" in m else "-",
            num(m["k_paper"], 3), f"{s['wall_s']:.0f}", f"{m['fem']['wall_s']:.1f}"]


def media_section(summary, config, figures):
    media = summary.get("media", {})
    if not media:
        return ""
    rows = [darcy_row(name, m) for name, m in media.items()]
    check_rows = (
        [[name, m["sph"]["resolution"], f"{m['body_forces'][0]:g}",
          num(m["sph"]["k_per_force"][0], 5),
          pct(m["sph"]["k_per_force"][0] / m["fem"]["k_darcy"] - 1, 2, "+"), "-", "-"]
         for name, m in media.items()]
        + [[name, c["resolution"], f"{c['body_force']:g}", num(c["k_darcy"], 5),
            pct(c["k_rel_diff"], 2, "+"), f"{c['steady_time']:.2f}", f"{c['wall_s']:.0f}"]
           for name, m in media.items() for c in m.get("resolution_check", [])])
    med = config["media"]
    rnd = media.get("random", {})
    return (
        "<h2>Porous media and the Darcy sweep (paper figures 4-7)</h2><p>Berea model: a "
        f"{1e3 * med['cell_size']:g} mm window of a segmented micro-CT section, smoothed "
        "(emulating the paper's low-resolution NMR image), resampled to the SPH lattice and "
        f"thresholded at porosity {med['porosity']:g}; both solvers see its pixels. Random "
        "medium: equal non-overlapping discs "
        + (f"of diameter {rnd['cylinder_diameter']:.4g} m (4/pi x the Berea mean solid "
           f"chord, {rnd['discs']} discs, seed {rnd['seed']})" if rnd else "")
        + f", porosity {med['porosity']:g}. SPH at each body force to steady state and "
        "averaged; FEM: the exact discs (random)"
        + berea_fem_words(media, med["resolution"])
        + ". k_darcy = nu x the slope of the superficial velocity against b; k (Eq. 11) uses "
        "the intrinsic average as the paper does. The paper's geometries differ from ours, "
        "so its k is an order-of-magnitude reference; the SPH-FEM difference is the check.</p>"
        + table(["medium", "porosity", "throat [dx]", "k SPH [m^2]", "R^2", "intercept "
                 "[m/s]", "k Eq. 11 [m^2]", "k FEM [m^2]", "SPH - FEM",
                 "k FEM, pixel image [m^2]", "SPH - FEM pixels", "k paper [m^2]",
                 "SPH wall [s]", "FEM wall [s]"], rows)
        + "<p>Resolution check: the same medium on finer SPH lattices at the first body "
        "force, against the same FEM permeability (the "
        f"{med['resolution']}-across row is that force's run of the sweep).</p>"
        + table(["medium", "particles across", "b [N/kg]", "k SPH [m^2]", "SPH - FEM",
                 "steady at [s]", "SPH wall [s]"], check_rows)
        + figures_html(figures, {
            "media_berea": "Berea model, step by step (paper figures 4, 5)",
            "media_random": "random medium (paper figure 6)",
            "media_darcy": "mean velocity against body force (paper figure 7)",
            "media_particles": "SPH particle fields of the media"}))


def runtime_section(summary, figures):
    bench = summary.get("benchmark", [])
    if not bench:
        return ""
    rows = [[b["case"], b["method"], html.escape(str(b.get("settings", ""))), b["label"],
             f"{b['error']:.3g}", html.escape(b["error_kind"]), f"{b['wall_s']:.3g}",
             b["steps"]] for b in bench]
    return ("<h2>Run time against error</h2><p>Wall time without JIT compilation. Cells: FEM "
            "error against its Richardson value, SPH error against the FEM permeability.</p>"
            + figures_html(figures, {"runtime_vs_error": "error against wall time"})
            + table(["case", "method", "settings", "resolution", "error", "error kind",
                     "wall [s]", "steps"], rows))


def stability_section(summary, figures):
    stab = summary.get("stability", [])
    if not stab:
        return ""
    rows = [[e["case"], e["parameter"], f"{e['value']:g}",
             "stable" if e["stable"] else "<b>unstable</b>", html.escape(e["reason"]),
             e["steps"], f"{e['error']:.3g}" if "error" in e else "-",
             f"{e['max_density_deviation']:.3g}" if "max_density_deviation" in e else "-"]
            for e in stab]
    return ("<h2>Stability (Poiseuille channel and cylinder cell)</h2><p>Each parameter "
            "varied alone from the defaults. Error: the steady L2 error against the series "
            "(channel), |k_SPH / k_FEM - 1| (cylinder cell; in the Reynolds sweep against "
            "the Stokes k, not used to classify).</p>"
            + figures_html(figures, {
                "stability_channel": "stability map, channel",
                "stability_cylinder": "stability map, cylinder cell",
                "stability_long_run": "time history of the long runs"})
            + table(["case", "parameter", "value", "class", "reason", "steps", "error",
                     "max density deviation"], rows))


def region_section(summary):
    region = summary.get("stability_region")
    if not region:
        return ""
    numbers = list(region["region"])

    def bound(k, which):
        v = region["region"][k][which]
        return "-" if v is None else num(v, 3)

    rows = [[label] + [bound(k, which) for k in numbers] + ["", ""]
            for label, which in (("stable up to", "stable_up_to"),
                                 ("unstable from", "unstable_from"))]
    for d in region["defaults"]:
        rows.append([html.escape(d["scene"])]
                    + [f"{num(d['numbers'][k], 3)} (x{d['margins'][k]:.2f})"
                       if k in d["margins"] else num(d["numbers"][k], 3) for k in numbers]
                    + ["automatic" if d["automatic"] else "fixed",
                       "yes" if d["margin_met"] else "<b>no</b>"])
    return (
        "<h2>Stable region and the defaults</h2><p>The region measured by the time-step and "
        "sound-speed sweeps, in the dimensionless numbers of an explicit weakly compressible "
        "run: Courant (c_s + V) dt / h, Fourier nu dt / h^2, force number dt sqrt(|b| / h), "
        "compressibility max(V^2, nu V / L, |b| L) / c_s^2. Below: every default scene of "
        "the study, with its margin (stable-up-to over its value) in brackets; required: "
        f"x{region['required_margin']:g} for the automatic time step and sound speed.</p>"
        + table(["", *numbers, "time step", "margin met"], rows))


def job_times_section(benchmarks):
    """Run time per job, from the Snakemake benchmark files under ``benchmarks`` of every job
    that has run (the report depends on all of them through the summary)."""
    paths = sorted(Path(benchmarks).rglob("*.tsv"))
    if not paths:
        return ""
    rows, total = [], 0.0
    for path in paths:
        b = pd.read_csv(path, sep="\t").iloc[-1]
        total += float(b["s"])
        rows.append([html.escape(str(path.relative_to(benchmarks).with_suffix(""))),
                     f"{float(b['s']):.1f}", f"{float(b['cpu_time']):.1f}",
                     f"{float(b['max_rss']):.0f}"])
    return ("<h2>Run time per job</h2><p>From the Snakemake <code>benchmark:</code> file of "
            "each job (wall time including start-up and JIT cache load; the tables above give "
            f"the solvers' own times without JIT). Sum: {total:.0f} s of job time.</p>"
            + table(["job", "wall [s]", "CPU [s]", "max RSS [MB]"], rows))


def speed_section(summary):
    speed = summary.get("sph_speed")
    if not speed:
        return ""
    rows = [[r["threads"], r["resolution"], r["particles"], r["steps"], f"{r['wall_s']:.3f}",
             f"{r['steps_per_s']:.0f}", f"{r['particle_steps_per_s']:.3e}"]
            for r in speed["runs"]]
    return ("<h2>SPH solver speed</h2><p>Poiseuille channel, fixed step count, JIT compile / "
            f"cache load {speed['compile_s']:.2f} s excluded.</p>"
            + table(["threads", "across", "particles", "steps", "wall [s]", "steps/s",
                     "particle-steps/s"], rows))


def software_section(summary):
    return ("<h2>Software and machine</h2>"
            + table(["package", "version"], [[k, v] for k, v in summary["software"].items()])
            + table(["machine", "value"], [[k, html.escape(str(v))]
                                           for k, v in summary["machine"].items()]))


def report_page(summary, config, figure_paths, benchmarks):
    """The whole HTML page: every section that has data, then how to rerun and the
    configuration in full."""
    figures = {Path(p).stem: p for p in figure_paths if str(p).endswith(".png")}
    sections = [
        validation_section(summary, config, figures),
        convergence_section(summary, figures),
        fem_cells_section(summary, config, figures),
        sph_cells_section(summary, config, figures),
        media_section(summary, config, figures),
        runtime_section(summary, figures),
        stability_section(summary, figures),
        region_section(summary),
        job_times_section(benchmarks),
        speed_section(summary),
        software_section(summary),
        f"<h2>How to rerun</h2><pre>{RERUN}</pre>",
        "<h2>Configuration</h2><pre>"
        f"{html.escape(yaml.safe_dump(config, sort_keys=False))}</pre>",
    ]
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>SPH vs FEM pore-scale "
            f"study</title><style>{STYLE}</style></head><body><h1>SPH vs FEM pore-scale "
            f"flow: study report</h1>{''.join(sections)}</body></html>")


def main(smk):
    log = jobs.setup_logging(smk.log[0])
    page = report_page(io.read_json(smk.input.summary), dict(smk.params.config),
                       smk.input.figures, "results/benchmarks")
    Path(smk.output[0]).parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(smk.output[0]).with_suffix(".part")
    tmp.write_text(page)
    tmp.replace(smk.output[0])
    log.info("wrote %s (%d bytes)", smk.output[0], len(page))


if __name__ == "__main__":   # as a Snakemake job; the tests import the sections
    main(snakemake)  # noqa: F821
