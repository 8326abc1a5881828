"""Snakemake job: the channel stability sweeps (sphcore.stability), one run per value."""

import pandas as pd

from porescale import io, jobs
from sphcore.simulation import Scheme, jit_warmup
from sphcore.stability import run_case

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
jobs.set_threads(smk.threads)
p = smk.params
st = p.stability
jit_warmup(Scheme.from_config(p.fluid, p.sph))   # the unperturbed scheme; sweeps compile their own
entries = []
for parameter, values in st["sweeps"].items():
    for value in values:
        e = run_case(parameter, value, st["resolution"], p.width, p.fluid, p.sph,
                     st["end_time"], st["error_bound"], st["seed"], p.body_force)
        entries.append(e)
        log.info("%s = %g: %s (%s) after %d steps, L2 error %s, max density deviation %s",
                 parameter, value, "stable" if e["stable"] else "UNSTABLE", e["reason"],
                 e["steps"], f"{e['error']:.4g}" if "error" in e else "-",
                 f"{e['max_density_deviation']:.3g}")
# the time-step sweep once more where the viscous limit sets dt (the finer channel), so that
# the Fourier number rises while the Courant number stays low
vc = st["viscous_check"]
for value in vc["time_step_factor"]:
    e = run_case("time_step_factor", value, vc["resolution"], p.width, p.fluid, p.sph,
                 vc["end_time"], st["error_bound"], st["seed"], p.body_force,
                 case=f"poiseuille_n{vc['resolution']}")
    entries.append(e)
    log.info("viscous check, %d across, dt x %g: %s (%s) after %d steps, L2 error %s",
             vc["resolution"], value, "stable" if e["stable"] else "UNSTABLE", e["reason"],
             e["steps"], f"{e['error']:.4g}" if "error" in e else "-")
io.write_dataframe(smk.output.table, pd.DataFrame(entries).drop(
    columns=["message", "history"], errors="ignore"))
io.write_json(smk.output.record, {"entries": entries, "settings": st})
