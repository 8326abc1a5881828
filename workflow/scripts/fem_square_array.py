"""Snakemake job: permeability of square arrays of cylinders over solid fraction, against the
drag of Sangani & Acrivos (1982), and with inertia at the cells' body force."""

import pandas as pd

from femref.cells import square_array_sweep
from porescale import io, jobs

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
rows = square_array_sweep(p.sweep["solid_fractions"], p.fem, p.fluid, p.sweep["level"],
                          p.cell_size, body_force=p.body_force,
                          navier_stokes=p.fem["navier_stokes"], log=log)
for row, ref in zip(rows, p.sweep["reference_drag"]):
    row["reference_drag"] = ref
    row["drag_rel_diff"] = (row["drag"] - ref) / ref
    log.info("c = %.2f: F/(mu U) = %.5g vs %.5g (%+.3f%%)", row["solid_fraction"], row["drag"],
             ref, 100 * row["drag_rel_diff"])
frame = pd.DataFrame(rows)
io.write_dataframe(smk.output.table, frame)
io.write_json(smk.output.record, {"level": p.sweep["level"], "points": rows,
                                  "max_abs_rel_diff": float(frame["drag_rel_diff"].abs().max())})
