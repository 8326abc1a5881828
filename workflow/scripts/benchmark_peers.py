"""Snakemake job: this study's SPH and PySPH 1.0b2 on the same Poiseuille channel, side by
side on this machine, in one job (so both see the same machine state).

Both run the 1 mm channel at `resolution` across, water, b = 0.02 N/kg, quintic kernel,
h / dx as in our scheme, our automatic sound speed and time step (PySPH's example would
choose c0 = 10 Vmax and its own dt; here both get the same). Measured:
- throughput: `steps` steps per thread count, wall time of the time stepping only (JIT or
  Cython compile, set-up and output excluded), fluid particle-steps/s; best of `repeats`.
- accuracy against time: a run to `end_time` on two threads saving the fluid velocities
  every `sample_interval`; the error at each saved time against the steady series solution
  in SUMMARY.md's norm, ||u - u_exact|| / (sqrt(N) max u_exact), and the wall time to reach
  (and stay below) each error threshold = simulated time x wall seconds per simulated
  second of that run.
"""

import json
import os
import subprocess
import time
from pathlib import Path

import numba
import numpy as np

from porescale import io, jobs
from sphcore import analytic
from porescale.benchmark import time_channel
from sphcore.scenes import poiseuille_channel
from sphcore.simulation import (Control, Scheme, Solver, choose_sound_speed, choose_time_step,
                                jit_warmup)

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
peer = p.peer
fluid, width, b = p.fluid, p.width, p.body_force
nu = fluid["kinematic_viscosity"]
res = peer["resolution"]
scheme = Scheme.from_config(fluid, p.sph)
scene = poiseuille_channel(res, width, b, nu)
c = choose_sound_speed(scene, scheme)
dt, limits = choose_time_step(scene, scheme, c, peer["sample_interval"])
steps_per_sample = int(round(peer["sample_interval"] / dt))
u_peak = analytic.poiseuille_peak(b, nu, width)
python = (Path(smk.input.env).parent / "bin" / "python").absolute()
work = Path(smk.output.record).parent / "pysph_work"
work.mkdir(parents=True, exist_ok=True)


def steady_error(y, u):
    exact = analytic.poiseuille(y, np.inf, b, nu, width)
    return float(np.sqrt(np.mean((u - exact) ** 2)) / u_peak)


def run_pysph(steps, output_every, threads, tag):
    settings = {"width": width, "resolution": res,
                "smoothing_length_ratio": scheme.smoothing_length_ratio,
                "density": fluid["density"], "viscosity": nu, "body_force": b,
                "sound_speed": c, "dt": dt, "steps": steps, "output_every": output_every,
                "openmp": True, "output_dir": str(work / f"out_{tag}")}
    sfile = work / f"settings_{tag}.json"
    sfile.write_text(json.dumps(settings))
    out = work / f"result_{tag}.npz"
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    start = time.perf_counter()
    proc = subprocess.run([str(python), smk.input.driver, str(sfile), str(out)], env=env,
                          capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"PySPH run {tag} failed (exit {proc.returncode}):\n"
                           f"{proc.stderr[-3000:]}")
    d = dict(np.load(out))
    d["process_s"] = time.perf_counter() - start
    return d


compile_s = jit_warmup(Scheme.from_config(fluid, p.sph))
log.info("ours: JIT compile or cache load %.2f s; c_s = %.4g m/s, dt = %.4g s (%s-limited)",
         compile_s, c, dt, min(limits, key=limits.get))
# PySPH compiles its generated Cython on first use of a configuration; a short untimed run
first = run_pysph(10, 0, 1, "compile")
log.info("PySPH: first run (Cython compile + set-up) %.1f s", first["setup_s"])
throughput = []
for threads in peer["threads"]:
    numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    ours = time_channel(res, width, fluid, p.sph, b, peer["steps"], repeats=peer["repeats"])
    best = None
    for rep in range(peer["repeats"]):
        r = run_pysph(peer["steps"], 0, threads, f"t{threads}_{rep}")
        best = r if best is None or r["solve_s"] < best["solve_s"] else best
    theirs = {"n_fluid": int(best["n_fluid"]), "n_wall": int(best["n_wall"]),
              "steps": int(best["steps"]), "wall_s": float(best["solve_s"]),
              "setup_s": float(best["setup_s"])}
    theirs["steps_per_s"] = theirs["steps"] / theirs["wall_s"]
    theirs["particle_steps_per_s"] = theirs["n_fluid"] * theirs["steps_per_s"]
    row = {"threads": threads, "ours": ours, "pysph": theirs,
           "ratio": ours["particle_steps_per_s"] / theirs["particle_steps_per_s"]}
    throughput.append(row)
    log.info("%d thread(s): ours %.3g fluid particle-steps/s (%.0f steps/s), PySPH %.3g "
             "(%.0f steps/s): ratio %.2f", threads, ours["particle_steps_per_s"],
             ours["steps_per_s"], theirs["particle_steps_per_s"], theirs["steps_per_s"],
             row["ratio"])

# accuracy against time, both on the largest thread count
threads = max(peer["threads"])
numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
n_samples = int(round(peer["end_time"] / peer["sample_interval"]))
times = [round((k + 1) * peer["sample_interval"], 12) for k in range(n_samples)]
control = Control(stop="time", end_time=peer["end_time"],
                  sample_interval=peer["sample_interval"], output_times=tuple(times),
                  progress_interval=10.0)
result = Solver(scene, scheme, control).run()
ours_hist = {"time": times,
             "error": [steady_error(result.snapshots[t]["positions"][:, 1],
                                    result.snapshots[t]["velocities"][:, 0]) for t in times],
             "wall_per_sim_s": result.wall_s / result.time}
r = run_pysph(int(round(peer["end_time"] / dt)), steps_per_sample, threads, "history")
their_hist = {"time": [float(t) for t in r["t"]],
              "error": [steady_error(y, u) for y, u in zip(r["y"], r["u"])],
              "wall_per_sim_s": float(r["solve_s"]) / float(r["steps"] * dt)}


def time_to(hist, threshold):
    """First saved time after which the error stays below threshold, and its wall time."""
    err = np.asarray(hist["error"])
    below = err <= threshold
    if not below[-1]:
        return None
    k = len(below) - np.argmax(~below[::-1]) if (~below).any() else 0
    t = hist["time"][k]
    return {"time": t, "wall_s": t * hist["wall_per_sim_s"]}


to_error = [{"threshold": th, "ours": time_to(ours_hist, th), "pysph": time_to(their_hist, th)}
            for th in peer["error_thresholds"]]
for row in to_error:
    log.info("error %.3g: ours %s, PySPH %s", row["threshold"], row["ours"], row["pysph"])
io.write_json(smk.output.record, {
    "case": "poiseuille", "resolution": res, "width": width, "body_force": b,
    "viscosity": nu, "sound_speed": c, "dt": dt,
    "smoothing_length_ratio": scheme.smoothing_length_ratio,
    # the terms of our pair loop in this run (the study scheme as a channel runs it)
    "ours_terms": {"density": scheme.density, "artificial_stress": scheme.artificial_stress,
                   "xsph": scheme.xsph, "wall_repulsion": scheme.wall_repulsion,
                   "transport_velocity": scheme.transport_velocity},
    "compile_s": {"ours": compile_s, "pysph_first_run": float(first["setup_s"])},
    "pysph_environment": io.read_json(smk.input.env), "throughput": throughput,
    "history": {"ours": ours_hist, "pysph": their_hist}, "time_to_error": to_error,
    "final_error": {"ours": ours_hist["error"][-1], "pysph": their_hist["error"][-1]}})
