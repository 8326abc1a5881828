"""Snakemake job: gather per-job results into results/summary.json (../shared/SUMMARY.md)."""

import pandas as pd

from porescale import io, jobs

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
CONTRACT_KEYS = ("resolution", "times", "l2_rel_error", "max_rel_error", "steps", "dt",
                 "sound_speed", "steady_time", "wall_s", "compile_s", "scheme")
EXTRA_KEYS = ("scheme_name", "particles", "end_time", "steps_per_s", "particle_steps_per_s",
              "dt_limits", "time_step_mode", "max_density_deviation", "list_rebuilds",
              "threads")

validation = {}
for name, path in zip(smk.params.entries, smk.input.validation):
    rec = io.read_json(path)
    validation[name] = {k: rec[k] for k in CONTRACT_KEYS + EXTRA_KEYS if rec.get(k) is not None}
convergence = {}
for path in smk.input.convergence:
    c = io.read_json(path)
    convergence[c["flow"]] = c
# run time against error, every case (built by the runtime_vs_error rule)
benchmark = [{k: v for k, v in row.items() if not (isinstance(v, float) and v != v)}
             for row in pd.read_csv(smk.input.runtime_vs_error).to_dict("records")]
validation["convergence"] = convergence

cells = {}
for path in smk.input.cells:
    rec = io.read_json(path)
    cells[rec["cell"]] = rec

media = {name: io.read_json(path) for name, path in zip(smk.params.media, smk.input.media)}

summary = {
    "software": jobs.software_versions(),
    "machine": jobs.machine(),
    "validation": validation,
    "benchmark": benchmark,
    "cells": cells,
    "media": media,
    "fem_checks": {"channel": io.read_json(smk.input.fem_channel),
                   "square_array": io.read_json(smk.input.fem_square_array)},
    "sph_speed": io.read_json(smk.input.sph_benchmark),
    # the study's one JIT compile (rule sph_jit); the jobs' compile_s is their cache load
    "sph_jit": io.read_json(smk.input.sph_jit),
    "stability": [{k: e[k] for k in ("case", "parameter", "value", "stable", "reason", "steps",
                                     "max_density_deviation", "error") if k in e}
                  for path in (smk.input.stability, smk.input.stability_cylinder)
                  for e in io.read_json(path)["entries"]],
    "stability_region": io.read_json(smk.input.stability_region),
}
io.write_json(smk.output[0], summary)
log.info("wrote %s", smk.output[0])
