"""Snakemake job: SPH on a porous medium at one body force, to steady state and averaged."""

import os
import sys

import numpy as np
import pandas as pd

from porescale import io, jobs, media
from porescale.averaging import porous_flow
from sphcore.porous import porous_cell
from sphcore.simulation import Control, NotSteady, Scheme, SimulationDiverged, jit_warmup

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
cell = media.load_medium(smk.input.geometry)
body_force = float(smk.wildcards.force)

scheme = Scheme.from_config(p.fluid, p.sph)
compile_s = jit_warmup(scheme, scenes=("cell",))
log.info("JIT compile / cache load: %.2f s; %d threads", compile_s, threads)
scene = porous_cell(cell, p.resolution, body_force, scheme.viscosity,
                    scheme.smoothing_length_ratio)
log.info("%s at b = %g N/kg: %d fluid + %d solid particles, lattice porosity %.5f "
         "(geometry %.5f)", cell.name, body_force, scene.n_fluid, scene.n_solid,
         scene.extra["lattice_porosity"], cell.porosity)
try:
    record, _, final, history = porous_flow(scene, cell, scheme,
                                            Control.from_config(p.run_control),
                                            profile_points=3, profile_snapshots=1, log=log,
                                            **p.averaging)
except (SimulationDiverged, NotSteady) as err:
    log.error("%s", err)
    sys.exit(1)
record.update(medium=cell.name, porosity=cell.porosity, body_force=body_force,
              scheme_name=p.scheme_name, compile_s=compile_s, threads=threads)
io.write_dataframe(smk.output.history, pd.DataFrame(history))
tmp = smk.output.particles + ".part.npz"
np.savez_compressed(tmp, positions=final.positions, velocities=final.velocities,
                    solid_positions=scene.solid_positions, spacing=scene.spacing)
os.replace(tmp, smk.output.particles)
io.write_json(smk.output.record, record)   # last: the record marks the job complete
