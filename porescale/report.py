"""The study's self-contained HTML report (results/report/index.html), section by section.

Every word that states a result is built from ``results/summary.json`` (../shared/SUMMARY.md)
and the effective configuration: the claims of the paper and the project's targets come
from the config's ``targets``, the numbers from the summary. The page opens with the answer
(:func:`answer_section`): each claim beside our number and its target, marked met or missed;
SPH against FEM on every geometry; the study's wall time by stage; the machine and the
commit. Figures are embedded as base64 PNGs, so the page has no external assets.
"""

import base64
import html
from pathlib import Path

import yaml

from .config import scheme
from .readme import LABELS
from .summary import SPEED_BENCHMARK, regular_cells


def medium_label(name):
    """A medium's name in words (the README table's label), else its key."""
    return LABELS["media"].get(name, name)


STYLE = ("body{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}"
         "table{border-collapse:collapse;margin:1em 0;font-size:13px}"
         "caption{caption-side:top;text-align:left;font-size:13px;color:#444;padding:2px 0}"
         "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}"
         "td:first-child,th:first-child{text-align:left}"
         "th{background:#eee}img{max-width:100%}figure{margin:1em 0}"
         "figcaption{font-size:13px;color:#555}pre{background:#f6f6f6;padding:1em;"
         "font-size:12px;overflow-x:auto}.met{color:#106010;font-weight:bold}"
         ".missed{color:#a01010;font-weight:bold}.untested{color:#666}"
         "nav ul{columns:2;font-size:14px}")

RERUN = ("bash workflow/run.sh reproduce      # everything\n"
         ".venv/bin/snakemake --cores 2 validation   # channel validation only\n"
         ".venv/bin/snakemake --cores 2 cells        # SPH vs FEM on the regular cells\n"
         ".venv/bin/snakemake --cores 2 media        # Berea, random medium, Darcy sweep\n"
         ".venv/bin/snakemake --cores 2 samples      # every sample of config samples:\n"
         ".venv/bin/snakemake --cores 2 stability    # stability sweeps\n"
         ".venv/bin/snakemake --cores 2 --config cells='{body_force: 0.4}'   # one value "
         "changed\n"
         ".venv/bin/snakemake --cores 2 --forcerun report   # rebuild this report")

MET, MISSED, UNTESTED = "met", "missed", "not tested"
# what each stage of the study (a rules file, workflow/rules/<stage>.smk) runs
STAGE_WORDS = {
    "jit": "JIT compile of the SPH kernels",
    "validation": "channel validation (Poiseuille, Couette)",
    "fem": "FEM reference: cells, channel check, square arrays",
    "cells": "SPH on the regular cells, FEM on their lattice staircase",
    "media": "porous media: geometry, FEM, SPH Darcy sweep",
    "samples": "the user's samples: geometry, FEM, SPH Darcy sweep",
    "benchmark": "solver speed, run time against error",
    "stability": "stability sweeps and region",
}
# a line through two points fits them exactly: linearity needs a third body force
MIN_DARCY_FORCES = 3


# --- formatting ----------------------------------------------------------------------------

def pct(x, digits=3, sign=""):
    return f"{100 * x:{sign}.{digits}f}%"


def num(x, digits=4):
    return f"{x:.{digits}g}"


def table(header, rows, caption=None):
    """An HTML table; ``caption`` states its norm and units once."""
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in row) + "</tr>" for row in rows)
    cap = f"<caption>{caption}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def figure(path, caption):
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def figures_html(figures, captions):
    """The figures named in ``captions`` ({file stem: caption}) that were made, in order."""
    return "".join(figure(figures[n], c) for n, c in captions.items() if n in figures)


def mark(met):
    """The met / missed / not tested mark of a claim (``met``: True, False or None)."""
    word, cls = {True: (MET, "met"), False: (MISSED, "missed")}.get(met, (UNTESTED,
                                                                          "untested"))
    return f'<span class="{cls}">{word}</span>'


def time_step_words(sph):
    """How a scheme (an sph section) chooses its time step."""
    ts = sph["time_step"]
    return f"dt = {ts['fixed']:g} s" if ts["mode"] == "fixed" else "the automatic time step"


# --- the answer: claims, SPH against FEM on every geometry, the study's time ----------------

def _largest(items):
    """(value, label) of the largest value of ``items`` [(value, label)], or None."""
    items = [i for i in items if i[0] is not None]
    return max(items, key=lambda i: i[0]) if items else None


def _channel_errors(validation, names, key):
    """[(error, where)] of every output time of the named channel entries."""
    out = []
    for name in names:
        e = validation.get(name)
        if not e:
            continue
        flow = name.split("_")[0]
        for t, err in zip(e["times"], e[key]):
            when = "steady" if t == "steady" else f"t = {t:g} s"
            out.append((err, f"{flow}, {when}, {e['resolution']} across"))
    return out


def claims(summary, config):
    """The paper's claims, each beside our number and the project's target: a list of
    {claim, paper, ours, target, met (True / False / None: not tested), section}."""
    t = config["targets"]
    val = summary.get("validation", {})
    rows = []
    paper_err = _largest(_channel_errors(val, ("poiseuille_paper", "couette_paper"),
                                         "max_rel_error"))
    if paper_err:
        rows.append({
            "claim": "Channel flows match the series solutions (figures 1, 2); the paper's "
                     "scheme",
            "paper": f"within {pct(t['paper_channel_error'], 0)}",
            "ours": f"{pct(paper_err[0], 2)} max error ({paper_err[1]})",
            "target": f"&lt; {pct(t['paper_channel_error'], 0)}",
            "met": paper_err[0] < t["paper_channel_error"], "section": "validation"})
    study_err = _largest(_channel_errors(val, ("poiseuille", "couette"), "l2_rel_error"))
    if study_err:
        rows.append({
            "claim": "The same with the study scheme "
                     f"(<code>{html.escape(config['study_scheme'])}</code>)",
            "paper": f"within {pct(t['paper_channel_error'], 0)}",
            "ours": f"{pct(study_err[0], 3)} L2 error ({study_err[1]})",
            "target": f"&le; {pct(t['channel_error'], 1)} L2 at every time",
            "met": study_err[0] <= t["channel_error"], "section": "validation"})
    cells = regular_cells(summary)
    cell_diffs = [(abs(c["k_rel_diff"]), f"k, {name}, {c['sph']['resolution']} across")
                  for name, c in cells.items() if "sph" in c]
    cell_diffs += [(err, f"profile x = {'L/2' if line == 'mid' else 'L'}, {name}")
                   for name, c in cells.items()
                   for line, err in c.get("profile_l2_rel_error", {}).items()]
    worst = _largest(cell_diffs)
    if worst:
        rows.append({
            "claim": "SPH agrees with FEM on the regular cells (figure 3)",
            "paper": "close agreement (no number)",
            "ours": f"{pct(worst[0], 2)} largest difference ({worst[1]})",
            "target": f"&le; {pct(t['cell_difference'], 1)}, k and both profiles",
            "met": worst[0] <= t["cell_difference"], "section": "cells"})
    sweep = [r for r in summary.get("cells", {}).get("square_array_sph", [])
             if r["resolution"] == config["cells"]["sph"]["resolution"] and not r["refused"]
             and r["narrowest_gap_spacings"] >= t["sweep_min_gap_spacings"]]
    if sweep:
        worst = max(sweep, key=lambda r: abs(r["k_rel_diff_navier_stokes"]))
        rows.append({
            "claim": "SPH agrees with FEM across porosities (square arrays; not in the paper)",
            "paper": "-",
            "ours": f"{pct(abs(worst['k_rel_diff_navier_stokes']), 2)} largest difference "
                    f"against FEM with inertia (solid fraction {worst['solid_fraction']:g}, "
                    f"{worst['resolution']} across)",
            "target": f"&le; {pct(t['sweep_difference'], 1)} where the narrowest gap is at "
                      f"least {t['sweep_min_gap_spacings']:g} spacings",
            "met": abs(worst["k_rel_diff_navier_stokes"]) <= t["sweep_difference"],
            "section": "square_array_sph"})
    media = summary.get("media", {})
    fits = [(m["sph"]["r2"], name, len(m["body_forces"])) for name, m in media.items()]
    if fits:
        r2, name, forces = min(fits)
        enough = min(f for _, _, f in fits) >= MIN_DARCY_FORCES
        rows.append({
            "claim": "Mean velocity is linear in the body force: Darcy flow (figure 7)",
            "paper": "linear",
            "ours": f"least R&sup2; = {r2:.6f} ({medium_label(name)}, "
                    f"{forces} body forces)",
            "target": f"R&sup2; &ge; {t['darcy_r2']:g} over at least {MIN_DARCY_FORCES} "
                      "forces",
            "met": (r2 >= t["darcy_r2"]) if enough else None, "section": "media"})
    factor = t["paper_k_factor"]
    for name, m in media.items():
        if "k_paper" not in m:
            continue
        ratio = m["sph"]["k_darcy"] / m["k_paper"]
        rows.append({
            "claim": f"Permeability of the {medium_label(name)} (figure 7)",
            "paper": f"{num(m['k_paper'], 3)} m&sup2;",
            "ours": f"{num(m['sph']['k_darcy'], 3)} m&sup2; SPH, {num(m['fem']['k_darcy'], 3)} "
                    f"m&sup2; FEM ({ratio:.3g}x the paper's)",
            "target": f"within {factor:g}x of the paper's (its geometry differs from ours)",
            "met": 1.0 / factor <= ratio <= factor, "section": "media"})
    return rows


def geometries(summary, config):
    """SPH against FEM on every geometry: a list of {geometry, kind, porosity, resolution,
    k_sph, k_fem, k_rel_diff, others [(resolution, difference)] of the other resolutions,
    target, met}."""
    t = config["targets"]
    rows = []
    for name, c in regular_cells(summary).items():
        if "sph" not in c:
            continue
        n = c["sph"]["resolution"]
        rows.append({"geometry": name, "kind": "regular cell", "porosity": c["porosity"],
                     "resolution": n, "k_sph": c["sph"]["k_darcy"],
                     "k_fem": c["fem"]["k_darcy"], "k_rel_diff": c["k_rel_diff"],
                     "others": [(r["resolution"], r["k_rel_diff"])
                                for r in c.get("resolutions", []) if r["resolution"] != n],
                     "target": t["cell_difference"]})
    for name, m in summary.get("media", {}).items():
        rows.append({"geometry": medium_label(name), "kind": "porous medium",
                     "porosity": m["porosity"], "resolution": m["sph"]["resolution"],
                     "k_sph": m["sph"]["k_darcy"], "k_fem": m["fem"]["k_darcy"],
                     "k_rel_diff": m["k_rel_diff"],
                     "others": [(r["resolution"], r["k_rel_diff"])
                                for r in m.get("resolution_check", [])],
                     "target": t["media_difference"]})
    for name, s in summary.get("samples", {}).items():
        rows.append({"geometry": name, "kind": f"sample ({s.get('kind', '')})",
                     "porosity": s["porosity"], "resolution": s["sph"]["resolution"],
                     "k_sph": s["sph"]["k_darcy"], "k_fem": s["fem"]["k_darcy"],
                     "k_rel_diff": s["k_rel_diff"],
                     "others": [(r["resolution"], r["k_rel_diff"])
                                for r in s.get("resolution_check", [])
                                if r["resolution"] != s["sph"]["resolution"]],
                     "target": t["media_difference"]})
    for r in rows:
        r["met"] = abs(r["k_rel_diff"]) <= r["target"]
    return rows


def stage_rows(study):
    """[(stage, jobs, job seconds, first start, last end)] of the study's stages (start
    and end in seconds from the study's first job start)."""
    out = []
    jobs = study.get("jobs", [])
    for stage, seconds in study.get("stages", {}).items():
        mine = [j for j in jobs if j["stage"] == stage]
        out.append((stage, len(mine), seconds, min((j["start_s"] for j in mine), default=0.0),
                    max((j["end_s"] for j in mine), default=0.0)))
    return out


def _minutes(seconds):
    return f"{seconds:.0f} s ({seconds / 60:.1f} min)"


def provenance_words(summary):
    """The commit, the run's dates, the machine and the main software, in one line."""
    study, machine = summary.get("study", {}), summary.get("machine", {})
    parts = []
    if "commit" in study:
        parts.append(f"commit <code>{html.escape(study['commit'][:12])}</code>"
                     + (" with uncommitted changes" if study.get("dirty") else ""))
    if "started" in study:
        parts.append(f"jobs run {html.escape(study['started'])} to "
                     f"{html.escape(study['finished'])}")
    cpu = machine.get("cpu_model") or machine.get("processor")
    parts.append("on " + ", ".join(html.escape(str(v)) for v in (
        f"{machine.get('cpus')} CPUs", cpu, machine.get("platform")) if v))
    soft = summary.get("software", {})
    parts.append(", ".join(f"{k} {html.escape(str(soft[k]))}" for k in
                           ("python", "numpy", "numba", "scikit-fem", "snakemake")
                           if k in soft))
    return "; ".join(p for p in parts if p) + "."


def answer_section(summary, config, links):
    """The first screen: the claims table, SPH against FEM on every geometry, the study's
    wall time by stage, the machine and the commit, then ``links`` [(id, title)] to every
    section below."""
    found, geos = claims(summary, config), geometries(summary, config)
    claim_rows = [[c["claim"], c["paper"], c["ours"], c["target"], mark(c["met"]),
                   f'<a href="#{c["section"]}">details</a>'] for c in found]
    geo_rows = [[html.escape(g["geometry"]), g["kind"], f"{g['porosity']:.4f}",
                 g["resolution"], num(g["k_sph"], 5), num(g["k_fem"], 5),
                 pct(g["k_rel_diff"], 2, "+"),
                 ", ".join(f"{n}: {pct(d, 2, '+')}" for n, d in g["others"]) or "-",
                 f"&le; {pct(g['target'], 0)}", mark(g["met"])]
                for g in geos]
    study = summary.get("study", {})
    count = {word: sum(1 for c in found if c["met"] is met)
             for word, met in ((MET, True), (MISSED, False), (UNTESTED, None))}
    headline = (f"The paper's {len(found)} claims below: {count[MET]} {MET}, "
                f"{count[MISSED]} {MISSED}" + (f", {count[UNTESTED]} {UNTESTED}"
                                               if count[UNTESTED] else "")
                + f"; SPH within its target of FEM on {sum(g['met'] for g in geos)} of "
                f"{len(geos)} geometries"
                + (f"; the study took {study['wall_s'] / 60:.1f} min" if "wall_s" in study
                   else "") + ".")
    target = config["targets"]["study_wall_time"]
    stage_html = ""
    if "wall_s" in study:
        job_s = study["job_s"]
        rows = [[html.escape(s), html.escape(STAGE_WORDS.get(s, "")), n, f"{sec:.0f}",
                 f"{100 * sec / job_s:.0f}%" if job_s else "-", f"{a:.0f} - {b:.0f}"]
                for s, n, sec, a, b in stage_rows(study)]
        rows.append(["all stages", "job time summed (jobs run side by side)",
                     len(study.get("jobs", [])), f"{job_s:.0f}", "100%", ""])
        speed = study.get("speed_benchmark_steps_per_s")
        stage_html = (
            f"<p><b>Study wall time: {_minutes(study['wall_s'])}</b>, first job start to "
            f"last job end; target &le; {_minutes(target)}: "
            f"{mark(study['wall_s'] <= target)}."
            + (f" Of it, {study['idle_s']:.0f} s had no job running (more than scheduling "
               "gaps: the jobs ran in several sessions)." if study.get("idle_s", 0.0)
               > 0.1 * study["wall_s"] else "")
            + (f" Speed benchmark: {speed:.0f} steps/s (Poiseuille "
               f"{SPEED_BENCHMARK['resolution']} x {SPEED_BENCHMARK['resolution']}, "
               f"{SPEED_BENCHMARK['threads']} threads)." if speed else "") + "</p>"
            + table(["stage", "what it runs", "jobs", "job time", "share", "from - to"],
                    rows, "Seconds of job wall time, from each job's Snakemake benchmark "
                    "file, else from Snakemake's record of the job; from - to: seconds after "
                    "the first job start."))
    nav = "".join(f'<li><a href="#{i}">{html.escape(title)}</a></li>' for i, title in links)
    return (
        '<section id="answer"><h2>The answer</h2>'
        f"<p><b>{headline}</b></p><p>{provenance_words(summary)}</p>"
        + table(["claim of the paper", "paper", "ours", "target", "", ""], claim_rows,
                "Channel errors relative to the peak steady velocity (SUMMARY norms: L2 = "
                "||u_SPH - u_exact||_2 / (sqrt(N) max|u_exact|), max = max|u_SPH - u_exact| / "
                "max|u_exact|); differences (SPH - FEM) / FEM; k in m&sup2;. Targets: the "
                "config's <code>targets</code>.")
        + table(["geometry", "kind", "porosity", "particles across", "k SPH", "k FEM",
                 "SPH - FEM", "other resolutions", "target", ""], geo_rows,
                "SPH against FEM Stokes on the same geometry: k in m&sup2;, differences "
                "(k_SPH - k_FEM) / k_FEM; other resolutions: particles across: difference.")
        + stage_html
        + f"<nav><p>Sections:</p><ul>{nav}</ul></nav></section>")


# --- the sections below the answer ----------------------------------------------------------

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
        "<p>The <em>paper</em> scheme uses the viscosity softening "
        f"{paper['viscosity_softening']:g} h^2 and {time_step_words(paper)}; the study scheme "
        f"uses {study['viscosity_softening']:g} h^2 and {time_step_words(study)}.</p>"
        + table(["case", "across", "time", "L2 error", "max error", "steps", "dt [s]",
                 "c_s [m/s]", "steady at [s]", "wall [s]", "JIT [s]"], rows,
                "Errors against the series solutions over all fluid particles: relative L2 = "
                "||u_sph - u_exact||_2 / (sqrt(N) max|u_exact(steady)|), relative max = "
                "max|u_sph - u_exact| / max|u_exact(steady)|.")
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
    return ("<p>Study scheme. The observed order is measured on the error against the series "
            "at the stop time (the discretisation error); the steady error also holds the "
            "start-up remainder left when the steady criterion stops the run.</p>"
            + table(["flow", "across", "L2 vs series at stop", "observed order",
                     "L2 vs steady", "stop time [s]", "wall [s]", "steps"], rows,
                    "Relative L2 errors as in the validation table (SUMMARY norm).")
            + figures_html(figures, {"channel_convergence": "steady error vs resolution"}))


def fem_cell_row(name, cell):
    f = cell["fem"]
    return [name, f"{cell['porosity']:.5f}", f"{cell['reynolds']:.3g}", f["dofs"],
            f"{f['h_min']:.3g}", num(f["u_superficial"]), num(f["u_intrinsic"]),
            num(f["k_darcy"], 6), num(f["k_extrapolated"], 6), pct(f["k_rel_error"]),
            num(f["k_navier_stokes"], 6), pct(f["k_navier_stokes_rel_diff"], sign="+"),
            f"{f['mesh_s']:.2f} / {f['assembly_s']:.2f} / {f['solve_s']:.2f}"]


def fem_cells_section(summary, config, figures):
    cells = regular_cells(summary)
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
        "<p>Taylor-Hood P2/P1 on "
        f"{meshes} gmsh meshes, periodic in x and y, b = "
        f"{', '.join(f'{b:g}' for b in forces)} N/kg. The workflow level is the coarsest "
        f"whose k and profiles are within {100 * accept:g}% of the extrapolated value and the "
        "finest level.</p>"
        + table(["cell", "porosity", "Re", "DOFs", "h_min [m]", "U [m/s]", "u_intr [m/s]",
                 "k [m^2]", "k extrapolated [m^2]", "k error", "k Navier-Stokes [m^2]",
                 "NS - Stokes", "mesh / assembly / solve [s]"], rows,
                "k_darcy = nu U / b with U the superficial velocity; k error: relative to the "
                "extrapolated k; NS - Stokes: (k_NS - k) / k; Re = u_intrinsic g / nu with g "
                "the narrowest gap.")
        + figures_html(figures, {"fem_profiles": "FEM u_x(y) on x = L/2 and x = L",
                                 "fem_convergence": "FEM mesh convergence of k"})
        + (f"<p>Channel check: Poiseuille max relative error "
           f"{ch['poiseuille']['max_rel_error']:.2e}, Couette "
           f"{ch['couette']['max_rel_error']:.2e} (P2 is exact for both).</p>" if ch else "")
        + "<h3>Square arrays of cylinders vs Sangani &amp; Acrivos (1982)</h3>"
        + table(["solid fraction", "k / L^2", "F/(mu U) femref", "F/(mu U) published",
                 "difference", "DOFs"], sq_rows,
                "Dimensionless drag per unit length F / (mu U) = L^2 / k; difference: "
                "(femref - published) / published.")
        + figures_html(figures, {"fem_square_array": "square-array drag vs Sangani & Acrivos"}))


def ladder_words(fit):
    """(observed order, extrapolated k, error estimate, against the FEM with inertia) of an
    SPH ladder (porescale.ladder.extrapolate), or why it is not extrapolated."""
    if fit is None or fit["error_estimate"] is None:
        return ["-", html.escape(fit["reason"]) if fit else "fewer than three rungs", "-", "-"]
    if not fit["asymptotic"]:
        return ["-", "not asymptotic: " + html.escape(fit["reason"]),
                num(fit["error_estimate"], 3), "-"]
    within = " (FEM within it)" if fit.get("fem_within_error") else " (FEM outside it)"
    return [f"{fit['observed_order']:.2f}", num(fit["extrapolated"], 6),
            num(fit["error_estimate"], 3), pct(fit["k_rel_diff_navier_stokes"], 2, "+") + within]


def ladder_table(cells):
    """The cells' SPH ladders, extrapolated where they are asymptotic."""
    rows = [[name] + ladder_words(c["ladder"]) for name, c in cells.items() if "ladder" in c]
    if not rows:
        return ""
    return ("<p>The SPH ladder extrapolated, as the FEM ladder is: observed order and "
            "Richardson-extrapolated k from the three finest rungs, where the increments "
            "have one sign, shrink, and each exceeds two combined standard errors.</p>"
            + table(["cell", "observed order", "k extrapolated [m^2]",
                     "error estimate [m^2]", "vs FEM with inertia"], rows,
                    "error estimate: |k_ext - k_finest| plus the finest run's standard error "
                    "where asymptotic, else the last increment (or two standard errors)."))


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
                     "steady at [s]", "steps", "wall [s]"], rows,
                    "k difference: (k_SPH - k_FEM) / k_FEM; scatter: relative standard "
                    "deviation of the mean velocity over the averaging time."))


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
    cells = regular_cells(summary)
    if not cells or not all("sph" in c for c in cells.values()):
        return ""
    rows = [[name, r["resolution"], r["particles"], num(r["k_sph"], 6), num(r["k_fem"], 6),
             pct(r["k_rel_diff_navier_stokes"], 2, "+") if "k_rel_diff_navier_stokes" in r
             else "-", pct(r["k_rel_diff"], 2, "+"), num(r["k_fem_lattice"], 6),
             pct(r["k_rel_diff_lattice"], 2, "+"), pct(r["scatter"], 2),
             pct(r["standard_error"]), pct(r["profile_l2_mid"], 2),
             pct(r["profile_l2_outlet"], 2), f"{r['steady_time']:.2f}",
             f"{r['average_time']:.2f}", r["steps"], f"{r['wall_s']:.1f}"]
            for name, c in cells.items() for r in c["resolutions"]]
    scheme_name = next(iter(cells.values()))["sph"].get("scheme_name", config["study_scheme"])
    return (
        "<p>SPH scheme "
        f"<code>{html.escape(scheme_name)}</code>: "
        f"{scheme_words(scheme(config, scheme_name))}. Each run goes to steady state and is "
        "then averaged (the averaging stops once the standard error is below "
        "cells.sph.average_tolerance, or at cells.sph.average_time). FEM on the lattice "
        "staircase: the same solver on the solid as the SPH lattice sees it (its points "
        "inside the obstacle, as pixels); the difference to it is the error of the SPH "
        "scheme without the staircase error of the particle geometry (zero for the square, "
        "whose sides lie between lattice rows).</p>"
        + table(["cell", "across", "fluid particles", "k SPH [m^2]", "k FEM [m^2]",
                 "vs FEM with inertia", "vs Stokes FEM", "k FEM, lattice staircase [m^2]",
                 "difference to it",
                 "scatter", "standard error of k", "L2 x = L/2", "L2 x = L",
                 "steady at [s]", "averaged for [s]", "steps", "wall [s]"], rows,
                "k = nu U / b with U the superficial velocity; differences (k_SPH - k_FEM) / "
                "k_FEM, against the FEM with inertia at the same body force (SPH carries it) "
                "and against the Stokes FEM (k FEM, the paper's comparison); profiles ||u_SPH - u_FEM||_2 / ||u_FEM||_2 over the line's points; "
                "scatter: relative standard deviation of the mean velocity over the "
                "averaging time; standard error: that of its time average.")
        + ladder_table(cells)
        + smoothing_table(cells)
        + figures_html(figures, {
            "cells_profiles": "SPH vs FEM u_x(y) (paper figure 3)",
            "cells_convergence": "SPH - FEM differences against resolution",
            "cells_particles": "SPH particle fields"}))


def square_array_sph_section(summary, figures):
    """SPH against FEM, with and without inertia, on the square-array sweep."""
    points = summary.get("cells", {}).get("square_array_sph")
    if not points:
        return ""
    rows = [[f"{r['solid_fraction']:g}", r["resolution"],
             "-" if r["narrowest_gap_spacings"] is None else f"{r['narrowest_gap_spacings']:.1f}",
             f"{r['reynolds']:.2f}",
             "refused: " + html.escape(r["refused"]) if r["refused"] else num(r["k_darcy"], 6),
             "" if r["refused"] else pct(r["k_rel_diff_navier_stokes"], 2, "+"),
             "" if r["refused"] else pct(r["k_rel_diff_stokes"], 2, "+"),
             "" if r["refused"] else pct(r["standard_error"]),
             "" if r["refused"] else r["steps"],
             "" if r["refused"] else f"{r['wall_s']:.1f}",
             ladder_words(r.get("ladder"))[1]
             if r["resolution"] == max(p["resolution"] for p in points
                                       if p["solid_fraction"] == r["solid_fraction"])
             else ""] for r in points]
    return (
        "<p>The cylinder arrays of the FEM's Sangani-Acrivos check, with SPH at the cells' "
        "body force, against the FEM of the same point with inertia (SPH carries it) and "
        "without (Stokes, the paper's comparison).</p>"
        + table(["solid fraction", "across", "narrowest gap [spacings]", "Re", "k SPH [m^2]",
                 "vs FEM with inertia", "vs Stokes FEM", "standard error of k", "steps",
                 "wall [s]", "k extrapolated [m^2]"], rows,
                "differences (k_SPH - k_FEM) / k_FEM; Re = u_intrinsic g / nu of the Stokes "
                "FEM, g the narrowest gap; a refused rung's gap is below "
                "cells.sph.min_throat_spacings.")
        + figures_html(figures, {
            "square_array_sph": "SPH - FEM on the square-array sweep",
            "square_array_sph_full": "SPH - FEM on the square-array sweep, every rung"}))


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
            ", ".join(pct(d, 2, "+") for d in m.get("k_rel_diff_navier_stokes", [])) or "-",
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
        "<p>Berea model: a "
        f"{1e3 * med['cell_size']:g} mm window of a segmented micro-CT section, smoothed "
        "(emulating the paper's low-resolution NMR image), resampled to the SPH lattice and "
        f"thresholded at porosity {med['porosity']:g}; both solvers see its pixels. Random "
        "medium: equal non-overlapping discs "
        + (f"of diameter {rnd['cylinder_diameter']:.4g} m (4/pi x the Berea mean solid "
           f"chord, {rnd['discs']} discs, seed {rnd['seed']})" if rnd else "")
        + f", porosity {med['porosity']:g}. SPH at each body force to steady state and "
        "averaged; FEM: the exact discs (random)"
        + berea_fem_words(media, med["resolution"])
        + ". The paper's geometries differ from ours, so its k is an order-of-magnitude "
        "reference; the SPH-FEM difference is the check.</p>"
        + table(["medium", "porosity", "throat [dx]", "k SPH [m^2]", "R^2", "intercept "
                 "[m/s]", "k Eq. 11 [m^2]", "k FEM [m^2]", "SPH - FEM",
                 "SPH k(b) - FEM with inertia, per b",
                 "k FEM, pixel image [m^2]", "SPH - FEM pixels", "k paper [m^2]",
                 "SPH wall [s]", "FEM wall [s]"], rows,
                "k_darcy = nu x the slope of the superficial velocity against b; k (Eq. 11) "
                "uses the intrinsic average as the paper does; differences (k_SPH - k_FEM) / "
                "k_FEM; with inertia: SPH's k = nu U / b at each b against the FEM's "
                "Navier-Stokes k at that b (the Stokes reference times k_NS / k_Stokes on "
                "the SPH raster's or the coarser disc level's mesh).")
        + "<p>Resolution check: the same medium on finer SPH lattices at the first body "
        "force, against the same FEM permeability (the "
        f"{med['resolution']}-across row is that force's run of the sweep).</p>"
        + table(["medium", "particles across", "b [N/kg]", "k SPH [m^2]", "SPH - FEM",
                 "steady at [s]", "SPH wall [s]"], check_rows,
                "k = nu U / b at one body force; SPH - FEM: (k_SPH - k_FEM) / k_FEM.")
        + figures_html(figures, {
            "media_berea": "Berea model, step by step (paper figures 4, 5)",
            "media_random": "random medium (paper figure 6)",
            "media_darcy": "mean velocity against body force (paper figure 7)",
            "media_particles": "SPH particle fields of the media"}))


def fem_order_words(fem):
    """A FEM ladder's observed order, or that it has none to extrapolate with."""
    if not fem.get("asymptotic"):
        return "not asymptotic: finest level"
    return f"{fem['observed_order']:.2f}"


def sample_rows(name, m):
    """One row of the samples table: SPH and FEM k, their differences and the FEM's own
    extrapolation error."""
    s, f = m["sph"], m["fem"]
    return [name, m["kind"], m["flow_direction"], f"{m['porosity']:.4f}",
            f"{m['throat_spacings'][str(s['resolution'])]:.1f}", s["resolution"],
            num(s["k_darcy"], 5), f"{s['r2']:.5f}", num(f["k_darcy"], 5),
            pct(m["extrapolation_rel_error"], 2), fem_order_words(f),
            pct(m["k_rel_diff"], 2, "+"),
            num(f["k_pixels"], 5) if "k_pixels" in f else "-",
            pct(m["k_rel_diff_pixels"], 2, "+") if "k_rel_diff_pixels" in m else "-",
            ", ".join(pct(d, 2, "+") for d in m["k_rel_diff_navier_stokes"]),
            ", ".join(f"{r:.2g}" for r in m["reynolds"]),
            f"{s['wall_s']:.0f}", f"{f['wall_s']:.1f}"]


def samples_section(summary, figures):
    """The user's samples: one table row each, the resolution check, and their figures."""
    found = summary.get("samples", {})
    if not found:
        return ""
    rows = [sample_rows(name, m) for name, m in found.items()]
    check = [[name, c["resolution"], f"{c['body_force']:g}", num(c["k_darcy"], 5),
              pct(c["standard_error"], 2), pct(c["k_rel_diff"], 2, "+"),
              pct(c["k_rel_diff_navier_stokes"], 2, "+"), c["steps"], f"{c['wall_s']:.0f}"]
             for name, m in found.items() for c in m["resolution_check"]]
    captions = {}
    for name in found:
        captions[f"sample_{name}_geometry"] = f"{name}: the sample on the SPH lattice"
        captions[f"sample_{name}"] = f"{name}: SPH against FEM"
    return (
        "<p>Each sample from the configuration's <code>samples:</code> list: FEM (Stokes) on "
        "a ladder of rasters or meshes, extrapolated, with its own error estimate; SPH at "
        "each body force to steady state and averaged; FEM with inertia at each body force "
        "beside it, since SPH carries inertia. The permeability's uncertainty is the "
        "SPH-FEM difference and the FEM extrapolation error side by side.</p>"
        + table(["sample", "kind", "flow", "porosity", "throat [dx]", "SPH across",
                 "k SPH [m^2]", "R^2", "k FEM [m^2]", "FEM extrapolation error", "FEM order",
                 "SPH - FEM (Stokes)", "k FEM, staircase [m^2]", "SPH - FEM staircase",
                 "SPH - FEM with inertia, per b", "Re per b", "SPH wall [s]", "FEM wall [s]"],
                rows,
                "k_darcy = nu x the slope of the superficial velocity against b; k FEM: "
                "extrapolated, of the exact shapes or of an image's smooth field (a segmented "
                "image: its smooth reading); k FEM, staircase: a segmented image's own "
                "pixels, or else the first SPH lattice's pixels (SPH smooths over pixel "
                "corners, so the two FEM values bracket what the image says); "
                "differences (k_SPH - k_FEM) / k_FEM; Re = u_intrinsic w / nu of the Stokes "
                "FEM, w the narrowest throat.")
        + table(["sample", "SPH across", "b [N/kg]", "k SPH [m^2]", "standard error",
                 "SPH - FEM (Stokes)", "SPH - FEM with inertia", "steps", "SPH wall [s]"],
                check, "SPH k at the first body force at each resolution; standard error of "
                "the time average, relative.")
        + figures_html(figures, captions))


def sample_page(name, record, figure_paths):
    """A sample's own HTML page (target sample_NAME): its section of the study report."""
    figures = {Path(p).stem: p for p in figure_paths if str(p).endswith(".png")}
    body = samples_section({"samples": {name: record}}, figures)
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>Sample {name}: SPH "
            f"against FEM</title><style>{STYLE}</style></head><body><h1>Sample "
            f"{html.escape(name)}: SPH against FEM</h1>{body}</body></html>")


def runtime_section(summary, figures):
    bench = summary.get("benchmark", [])
    if not bench:
        return ""
    rows = [[b["case"], b["method"], html.escape(str(b.get("settings", ""))), b["label"],
             f"{b['error']:.3g}", html.escape(b["error_kind"]), f"{b['wall_s']:.3g}",
             b["steps"]] for b in bench]
    return ("<p>Wall time without JIT compilation. Cells: FEM error against its Richardson "
            "value, SPH error against the FEM permeability.</p>"
            + figures_html(figures, {"runtime_vs_error": "error against wall time"})
            + table(["case", "method", "settings", "resolution", "error", "error kind",
                     "wall [s]", "steps"], rows,
                    "Each error in the norm its row names (error kind), relative."))


def stability_section(summary, figures):
    stab = summary.get("stability", [])
    if not stab:
        return ""
    rows = [[e["case"], e["parameter"], f"{e['value']:g}",
             "stable" if e["stable"] else "<b>unstable</b>", html.escape(e["reason"]),
             e["steps"], f"{e['error']:.3g}" if "error" in e else "-",
             f"{e['max_density_deviation']:.3g}" if "max_density_deviation" in e else "-"]
            for e in stab]
    return ("<p>Each parameter varied alone from the defaults.</p>"
            + figures_html(figures, {
                "stability_channel": "stability map, channel",
                "stability_cylinder": "stability map, cylinder cell",
                "stability_long_run": "time history of the long runs"})
            + table(["case", "parameter", "value", "class", "reason", "steps", "error",
                     "max density deviation"], rows,
                    "Error: the steady L2 error against the series (channel; SUMMARY norm), "
                    "|k_SPH / k_FEM - 1| (cylinder cell; in the Reynolds sweep against the "
                    "Stokes k, not used to classify); max density deviation: max |rho / rho0 - "
                    "1|; all dimensionless."))


def region_section(summary):
    region = summary.get("stability_region")
    if not region:
        return ""
    regions = region["regions"]
    numbers = list(next(iter(regions.values())))

    def bound(kind, k, which):
        v = regions[kind][k][which]
        return "-" if v is None else num(v, 3)

    rows = [[label, kind] + [bound(kind, k, which) for k in numbers] + ["", ""]
            for kind in regions
            for label, which in (("stable up to", "stable_up_to"),
                                 ("unstable from", "unstable_from"))]

    def cell(d, k):
        if k not in d["numbers"]:
            # the viscous term implicit: its bound is the time-step criterion, not the region
            return "implicit"
        if k in d["margins"]:
            return f"{num(d['numbers'][k], 3)} (x{d['margins'][k]:.2f})"
        return num(d["numbers"][k], 3)

    for d in region["defaults"]:
        rows.append([html.escape(d["scene"]), d["kind"]] + [cell(d, k) for k in numbers]
                    + ["automatic" if d["automatic"] else "fixed",
                       "yes" if d["margin_met"] else "<b>no</b>"])
    return (
        "<p>The region measured by the time-step and sound-speed sweeps, per scene kind: "
        "channel (no solid particles; the channel sweeps) and porous (solid particles; the "
        "cylinder-cell sweeps and the square-array viscous check), because solid particles "
        "under the surface no-slip lower the explicit step's Fourier edge. Below: every "
        "default scene of the study, with its kind and, in brackets, its margin "
        "(stable-up-to of its kind over its value) (\"implicit\": the scene takes the "
        "viscous term implicitly, whose bound is sph.time_step.viscous_implicit, not this "
        f"region); required: x{region['required_margin']:g} for the automatic time step and "
        "sound speed.</p>"
        + table(["", "kind", *numbers, "time step", "margin met"], rows,
                "Dimensionless numbers of an explicit weakly compressible run: Courant (c_s + "
                "V) dt / h, Fourier nu dt / h^2, force number dt sqrt(|b| / h), "
                "compressibility max(V^2, nu V / L, |b| L) / c_s^2."))


def job_times_section(summary):
    """Run time per job, from the summary's study records (benchmark files and logs)."""
    jobs = summary.get("study", {}).get("jobs", [])
    if not jobs:
        return ""
    rows = [[html.escape(j["job"]), html.escape(j["stage"]), f"{j['wall_s']:.1f}",
             f"{j['cpu_s']:.1f}" if "cpu_s" in j else "-",
             f"{j['max_rss_mb']:.0f}" if "max_rss_mb" in j else "-",
             f"{j['start_s']:.0f}", j["timed_by"]]
            for j in sorted(jobs, key=lambda j: j["job"])]
    return ("<p>Wall time including start-up and the JIT cache load; the tables above give the "
            "solvers' own times without JIT. Jobs with a Snakemake benchmark file are timed by "
            "it, the others by the start and end Snakemake recorded for them (by their log "
            "where it has none).</p>"
            + table(["job", "stage", "wall [s]", "CPU [s]", "max RSS [MB]", "start [s]",
                     "timed by"], rows,
                    "Seconds, MB; start: seconds after the study's first job start."))


def speed_section(summary):
    speed = summary.get("sph_speed")
    if not speed:
        return ""
    rows = [[r["threads"], r["resolution"], r["particles"], r["steps"], f"{r['wall_s']:.3f}",
             f"{r['steps_per_s']:.0f}", f"{r['particle_steps_per_s']:.3e}"]
            for r in speed["runs"]]
    return (table(["threads", "across", "particles", "steps", "wall [s]", "steps/s",
                   "particle-steps/s"], rows,
                  "Poiseuille channel, fixed step count; the JIT compile / cache load "
                  f"({speed['compile_s']:.2f} s) excluded."))


def software_section(summary):
    return (table(["package", "version"], [[k, v] for k, v in summary["software"].items()])
            + table(["machine", "value"], [[k, html.escape(str(v))]
                                           for k, v in summary["machine"].items()]))


def sections(summary, config, figures):
    """[(id, title, body)] of every section below the answer that has data."""
    out = [
        ("validation", "Channel validation (paper figures 1 and 2)",
         validation_section(summary, config, figures)),
        ("convergence", "Resolution check of the channels", convergence_section(summary,
                                                                                 figures)),
        ("fem", "FEM reference on the regular cells", fem_cells_section(summary, config,
                                                                         figures)),
        ("cells", "SPH against FEM on the regular cells (paper figure 3)",
         sph_cells_section(summary, config, figures)),
        ("square_array_sph", "SPH against FEM across porosities (square arrays)",
         square_array_sph_section(summary, figures)),
        ("media", "Porous media and the Darcy sweep (paper figures 4-7)",
         media_section(summary, config, figures)),
        ("samples", "Your samples: SPH against FEM", samples_section(summary, figures)),
        ("runtime", "Run time against error", runtime_section(summary, figures)),
        ("stability", "Stability (Poiseuille channel and cylinder cell)",
         stability_section(summary, figures)),
        ("region", "Stable region and the defaults", region_section(summary)),
        ("jobs", "Run time per job", job_times_section(summary)),
        ("speed", "SPH solver speed", speed_section(summary)),
        ("software", "Software and machine", software_section(summary)),
        ("rerun", "How to rerun", f"<pre>{html.escape(RERUN)}</pre>"),
        ("configuration", "Configuration",
         f"<pre>{html.escape(yaml.safe_dump(config, sort_keys=False))}</pre>"),
    ]
    return [s for s in out if s[2]]


def page(summary, config, figure_paths):
    """The whole HTML page: the answer, then every section that has data, how to rerun and
    the configuration in full."""
    figures = {Path(p).stem: p for p in figure_paths if str(p).endswith(".png")}
    below = sections(summary, config, figures)
    body = "".join(f'<section id="{i}"><h2>{html.escape(title)}</h2>{content}</section>'
                   for i, title, content in below)
    return (f"<!DOCTYPE html><html><head><meta charset='utf-8'><title>SPH vs FEM pore-scale "
            f"study</title><style>{STYLE}</style></head><body><h1>SPH vs FEM pore-scale "
            f"flow: study report</h1>"
            f"{answer_section(summary, config, [(i, t) for i, t, _ in below])}{body}"
            "</body></html>")
