"""Benchmark of the SPH channel solver: particles, steps, wall seconds, particle-steps/s.

Run ``python -m porescale.benchmark --config config/config.yaml`` (add ``--json FILE`` to store
the numbers). JIT compilation is timed separately (first warm-up call) and excluded from the
run times; each case runs a fixed number of steps of the Poiseuille channel with the study
scheme, after one untimed run of the same case to settle caches. The viscous term is
explicit (``config.with_explicit_viscosity``): the reading is the study's machine-speed
reference, comparable across versions; the implicit step's cost is in docs/decisions.md
(D48).
"""

import argparse
import sys
import time

import numba

from sphcore.scenes import poiseuille_channel
from sphcore.simulation import (Control, Scheme, Solver, choose_sound_speed, choose_time_step,
                                jit_warmup)

from . import config as study_config
from . import io


def time_channel(resolution, width, fluid, sph, body_force, steps, repeats=3):
    """Best-of-`repeats` timing of `steps` Poiseuille steps; returns a dict of numbers."""
    scheme = Scheme.from_config(fluid, sph)
    scene = poiseuille_channel(resolution, width, body_force, fluid["kinematic_viscosity"])
    # one chunk of `steps` steps, so no Python runs between steps of the timed run
    dt, _ = choose_time_step(scene, scheme, choose_sound_speed(scene, scheme), 1.0)
    control = Control(stop="steps", steps=steps, sample_interval=dt * steps,
                      progress_interval=1e9)
    best = None
    for _ in range(repeats + 1):   # the first run is untimed warm-up of this case
        result = Solver(scene, scheme, control).run()
        best = result if best is None else min(best, result, key=lambda r: r.wall_s)
    return {"case": "poiseuille", "resolution": resolution, "particles": scene.n_fluid,
            "steps": steps, "wall_s": best.wall_s, "steps_per_s": steps / best.wall_s,
            "particle_steps_per_s": best.particle_steps_per_s, "dt": best.dt,
            "list_rebuilds": best.list_rebuilds, "threads": numba.get_num_threads()}


def run_benchmark(resolutions, threads, steps, width, fluid, sph, body_force, out=sys.stdout):
    """Time every (threads, resolution) case; print a table; return the numbers."""
    start = time.perf_counter()
    compile_s = jit_warmup(Scheme.from_config(fluid, sph), scenes=("channel",))
    print(f"JIT compile (or cache load): {compile_s:.2f} s", file=sys.stderr)
    rows = []
    print(f"{'threads':>7} {'across':>6} {'particles':>9} {'steps':>6} {'wall_s':>8} "
          f"{'steps/s':>8} {'particle-steps/s':>16}", file=out)
    for n_threads in threads:
        numba.set_num_threads(min(n_threads, numba.config.NUMBA_NUM_THREADS))
        for res in resolutions:
            row = time_channel(res, width, fluid, sph, body_force, steps)
            rows.append(row)
            print(f"{row['threads']:>7} {res:>6} {row['particles']:>9} {row['steps']:>6} "
                  f"{row['wall_s']:>8.3f} {row['steps_per_s']:>8.0f} "
                  f"{row['particle_steps_per_s']:>16.3e}", file=out, flush=True)
    return {"compile_s": compile_s, "total_s": time.perf_counter() - start, "runs": rows}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="config/config.yaml")
    ap.add_argument("--resolutions", type=int, nargs="+")
    ap.add_argument("--threads", type=int, nargs="+")
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--json", help="write the numbers to this file")
    args = ap.parse_args(argv)
    cfg = study_config.load(args.config)
    bench = cfg.get("benchmark", {})
    out = run_benchmark(args.resolutions or bench.get("resolutions", [40, 80]),
                        args.threads or bench.get("threads", [numba.config.NUMBA_NUM_THREADS]),
                        args.steps, cfg["validation"]["width"], cfg["fluid"],
                        study_config.with_explicit_viscosity(
                            study_config.scheme(cfg, cfg["study_scheme"], "channel")),
                        cfg["validation"]["poiseuille"]["body_force"])
    if args.json:
        io.write_json(args.json, out)
    return out


if __name__ == "__main__":
    main()
