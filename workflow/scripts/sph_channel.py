"""Snakemake job: one SPH channel run (flow, scheme, resolution) and its errors."""

import sys

import pandas as pd

from porescale import io, jobs
from sphcore.simulation import NotSteady, Scheme, SimulationDiverged, jit_warmup
from porescale.validation import run_channel

smk = snakemake  # noqa: F821  (injected by Snakemake)
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
flow, scheme, resolution = smk.wildcards.flow, smk.wildcards.scheme, int(smk.wildcards.resolution)

compile_s = jit_warmup(Scheme.from_config(p.fluid, p.sph), scenes=("channel",))
log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
try:
    record, profiles, history = run_channel(flow, resolution, p.width, p.fluid, p.sph,
                                            p.run_control, p.flow_params, p.output_times,
                                            p.series_terms)
except (SimulationDiverged, NotSteady) as err:
    log.error("%s", err)
    sys.exit(1)

record.update(scheme_name=scheme, scheme=dict(p.scheme_differences), compile_s=compile_s,
              threads=threads)
for t, e2, emax in zip(record["times"], record["l2_rel_error"], record["max_rel_error"]):
    log.info("t = %s: L2 %.4f%%, max %.4f%%", t, 100 * e2, 100 * emax)
frames = [pd.DataFrame({"time": str(pr["time"]), "y": pr["y"], "u_sph": pr["u_sph"],
                        "u_exact": pr["u_exact"]}) for pr in profiles]
io.write_dataframe(smk.output.profiles, pd.concat(frames, ignore_index=True))
io.write_dataframe(smk.output.history, pd.DataFrame(history))
io.write_json(smk.output.record, record)   # last: the record marks the job complete
