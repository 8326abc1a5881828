"""Snakemake job: SPH on one regular cell at one resolution, to steady state and averaged."""

import os
import sys

import numpy as np
import pandas as pd

from porescale import io, jobs, media
from porescale.averaging import run_cell
from porescale.config import regular_cell
from porescale.media_jobs import exit_on_medium_error
from sphcore.simulation import NotSteady, SimulationDiverged

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
cell = regular_cell(p.geometry, smk.wildcards.cell)
resolution = int(smk.wildcards.resolution)

with exit_on_medium_error(log):
    # the gaps as the lattice sees them: refuse a resolution too coarse for them
    throat = media.check_medium(media.lattice_raster(cell, resolution), cell.name, resolution,
                                p.min_throat_spacings, key="cells.sph.min_throat_spacings")
log.info("%s: narrowest gap %.1f lattice spacings at %d across", cell.name, throat,
         resolution)
try:
    record, profiles, final, history, scene, _ = run_cell(
        cell, resolution, p.fluid, p.sph, p.body_force, p.run_control, p.averaging,
        p.profile_points, p.profile_snapshots, log)
except (SimulationDiverged, NotSteady) as err:
    log.error("%s", err)
    sys.exit(1)
record.update(scheme_name=p.scheme_name, threads=threads)
io.write_dataframe(smk.output.profiles, pd.DataFrame(
    {"y": profiles["y"], "u_mid": profiles["mid"], "u_outlet": profiles["outlet"]}))
io.write_dataframe(smk.output.history, pd.DataFrame(
    history))
tmp = smk.output.particles + ".part.npz"
np.savez_compressed(tmp, positions=final.positions, velocities=final.velocities,
                    solid_positions=scene.solid_positions, spacing=scene.spacing)
os.replace(tmp, smk.output.particles)
io.write_json(smk.output.record, record)   # last: the record marks the job complete
