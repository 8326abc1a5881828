"""Snakemake job: the stability sweeps on the cylinder cell (sphcore.stability), one run per
value, errors against the converged FEM permeability."""

import pandas as pd

from porescale import io, jobs
from porescale.config import regular_cell
from sphcore.simulation import Scheme, jit_warmup
from sphcore.stability import run_cell_case

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
jobs.set_threads(smk.threads)
p = smk.params
st = p.stability
fem = io.read_json(smk.input.fem)
cell = regular_cell({"cells": p.geometry}, "cylinder")
jit_warmup(Scheme.from_config(p.fluid, p.sph))   # the unperturbed scheme; sweeps compile their own
entries = []
for parameter, values in st["sweeps"].items():
    for value in values:
        e = run_cell_case(parameter, value, cell, st["resolution"], p.fluid, p.sph,
                          p.body_force, st["end_time"], fem["fem"]["k_darcy"],
                          fem["reynolds"], st["error_bound"], p.seed)
        entries.append(e)
        log.info("%s = %g: %s (%s) after %d steps, k error %s, max density deviation %s",
                 parameter, value, "stable" if e["stable"] else "UNSTABLE", e["reason"],
                 e["steps"], f"{e['error']:.4g}" if "error" in e else "-",
                 f"{e['max_density_deviation']:.3g}")
io.write_dataframe(smk.output.table, pd.DataFrame(entries).drop(
    columns=["message", "history"], errors="ignore"))
io.write_json(smk.output.record, {"entries": entries, "settings": st,
                                  "k_reference": fem["fem"]["k_darcy"],
                                  "reynolds_reference": fem["reynolds"]})
