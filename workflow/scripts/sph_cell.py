"""Snakemake job: SPH on one regular cell at one resolution, to steady state and averaged."""

import os
import sys

import numpy as np
import pandas as pd

from porescale import io, jobs, media
from porescale.config import regular_cell
from porescale.averaging import porous_flow
from porescale.media_jobs import exit_on_medium_error
from sphcore.porous import porous_cell
from sphcore.simulation import Control, NotSteady, Scheme, SimulationDiverged, jit_warmup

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
scheme = Scheme.from_config(p.fluid, p.sph)
compile_s = jit_warmup(scheme, scenes=("cell",))
log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
scene = porous_cell(cell, resolution, p.body_force, scheme.viscosity,
                    scheme.smoothing_length_ratio)
log.info("%s: %d fluid + %d solid particles (%d deep solid dropped), lattice porosity %.5f "
         "(geometry %.5f)", cell.name, scene.n_fluid, scene.n_solid,
         scene.extra["solid_particles_dropped"], scene.extra["lattice_porosity"],
         cell.porosity)
try:
    record, profiles, final, history = porous_flow(
        scene, cell, scheme, Control.from_config(p.run_control),
        profile_points=p.profile_points, profile_snapshots=p.profile_snapshots, log=log,
        **p.averaging)
except (SimulationDiverged, NotSteady) as err:
    log.error("%s", err)
    sys.exit(1)
record.update(cell=cell.name, porosity=cell.porosity, body_force=p.body_force,
              smoothing_length_ratio=scheme.smoothing_length_ratio,
              scheme_name=p.scheme_name, compile_s=compile_s, threads=threads)
io.write_dataframe(smk.output.profiles, pd.DataFrame(
    {"y": profiles["y"], "u_mid": profiles["mid"], "u_outlet": profiles["outlet"]}))
io.write_dataframe(smk.output.history, pd.DataFrame(
    history))
tmp = smk.output.particles + ".part.npz"
np.savez_compressed(tmp, positions=final.positions, velocities=final.velocities,
                    solid_positions=scene.solid_positions, spacing=scene.spacing)
os.replace(tmp, smk.output.particles)
io.write_json(smk.output.record, record)   # last: the record marks the job complete
