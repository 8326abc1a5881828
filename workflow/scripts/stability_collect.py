"""Snakemake job: the sweeps of one stability case (channel or cylinder cell) in one record
and one table, in the configured order of the sweeps."""

import pandas as pd

from porescale import io, jobs

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
entries = [e for path in smk.input.sweeps for e in io.read_json(path)["entries"]]
record = {"entries": entries, "settings": smk.params.settings}
if "fem" in smk.input.keys():
    fem = io.read_json(smk.input.fem)
    record.update(k_reference=fem["fem"]["k_darcy"], reynolds_reference=fem["reynolds"])
unstable = [f"{e['parameter']} = {e['value']:g}" for e in entries if not e["stable"]]
log.info("%d runs from %d sweeps; unstable: %s", len(entries), len(smk.input.sweeps),
         ", ".join(unstable) or "none")
io.write_dataframe(smk.output.table, pd.DataFrame(entries).drop(
    columns=["message", "history"], errors="ignore"))
io.write_json(smk.output.record, record)
