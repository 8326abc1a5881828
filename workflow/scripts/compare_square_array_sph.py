"""Snakemake job: SPH against FEM on the square-array sweep, with and without inertia: the
table, the record (results/summary.json's cells.square_array_sph) and the figure."""

import matplotlib

matplotlib.use("Agg")
import pandas as pd  # noqa: E402

from porescale import array_sweep, io, jobs, plots  # noqa: E402

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
fem = io.read_json(smk.input.fem)
rows = array_sweep.comparison(fem, [io.read_json(path) for path in smk.input.sph])
for row in rows:
    if row["refused"]:
        log.info("c = %g, %d across: refused (%s)", row["solid_fraction"], row["resolution"],
                 row["refused"])
    else:
        log.info("c = %g, %d across: k_SPH / k_FEM - 1 = %+.3f%% with inertia, %+.3f%% "
                 "Stokes (standard error %.3f%%, Re %.2f)", row["solid_fraction"],
                 row["resolution"], 100 * row["k_rel_diff_navier_stokes"],
                 100 * row["k_rel_diff_stokes"], 100 * row["standard_error"], row["reynolds"])
io.write_dataframe(smk.output.table, pd.DataFrame(rows))
plots.save_figure(plots.square_array_sph_figure(rows), smk.output.figure,
                  smk.output.figure_svg)
io.write_json(smk.output.record, {"points": array_sweep.summary_entries(rows)})
