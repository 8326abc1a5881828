"""Snakemake job: SPH on one point of the square-array sweep at one resolution, to steady
state and averaged; a rung whose narrowest gap is too narrow is recorded as refused."""

import sys

from porescale import array_sweep, io, jobs
from porescale.averaging import run_cell
from porescale.geometry import cylinder_for_solid_fraction
from sphcore.simulation import NotSteady, SimulationDiverged

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
threads = jobs.set_threads(smk.threads)
p = smk.params
fraction, resolution = float(smk.wildcards.fraction), int(smk.wildcards.resolution)
cell = cylinder_for_solid_fraction(fraction, p.cell_size)
throat, reason = array_sweep.narrowest_gap(cell, resolution, p.min_throat_spacings)
if reason:
    log.warning("%s: refused: %s", cell.name, reason)
    io.write_json(smk.output.record, array_sweep.refused_record(fraction, resolution, cell,
                                                                throat, reason))
    sys.exit(0)
fem = array_sweep.fem_point(io.read_json(smk.input.fem), fraction)
log.info("%s: narrowest gap %.1f lattice spacings at %d across; sound speed from the Stokes "
         "FEM's peak speed %.4g m/s", cell.name, throat, resolution, fem["peak_speed"])
try:
    record, _, _, history, _, _ = run_cell(
        cell, resolution, p.fluid, p.sph, p.body_force, p.run_control, p.averaging,
        p.profile_points, p.profile_snapshots, log, velocity_scale=fem["peak_speed"])
except (SimulationDiverged, NotSteady) as err:
    log.error("%s", err)
    sys.exit(1)
record.update(solid_fraction=fraction, narrowest_gap_spacings=throat,
              scheme_name=p.scheme_name, threads=threads)
io.write_json(smk.output.record, record)   # last: the record marks the job complete
