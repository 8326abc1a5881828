"""Snakemake job: one stability sweep on the cylinder cell (porescale.stability), one run per
value of the parameter named by the wildcard, errors against the converged FEM
permeability."""

from porescale import io, jobs
from porescale.config import regular_cell
from sphcore.simulation import Scheme, jit_warmup
from porescale.stability import describe, run_cell_case

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
st = p.stability
parameter = smk.wildcards.parameter
fem = io.read_json(smk.input.fem)
cell = regular_cell({"cells": p.geometry}, "cylinder")
# the unperturbed scheme; a sweep that switches a term compiles its own variant
compile_s = jit_warmup(Scheme.from_config(p.fluid, p.sph), scenes=("cell",))
log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
entries = []
for value in p.values:
    e = run_cell_case(parameter, value, cell, st["resolution"], p.fluid, p.sph,
                      p.body_force, st["end_time"], fem["fem"]["k_darcy"],
                      fem["reynolds"], st["error_bound"], p.seed)
    entries.append(e)
    log.info("%s", describe(e, "k error"))
io.write_json(smk.output[0], {"parameter": parameter, "entries": entries,
                              "compile_s": compile_s, "threads": threads})
