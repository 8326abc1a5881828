"""Snakemake job: FEM permeability of a porous medium at unit body force (femref.media):
the exact discs at two mesh levels, or the Berea model's raster ladder extrapolated; and k
with inertia over k of Stokes at each body force of the SPH sweep."""

from femref.media import disc_levels, navier_stokes_ratios, raster_ladder
from porescale import io, jobs, media
from porescale.geometry import fem_geometry

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p = smk.params
cell = media.load_medium(smk.input.geometry)
if hasattr(cell, "pixel_size"):
    rasters = [cell] + [media.load_medium(path) for path in smk.input.fine]
    fem = raster_ladder([(fem_geometry(r), r.pixel_size, r.nx) for r in rasters], p.fem,
                        p.fluid, p.order, log=log)
    spacing = cell.pixel_size
else:
    fem = disc_levels(fem_geometry(cell), p.fem, p.fluid, p.order, log=log)
    spacing = None
# on the SPH raster's (the coarser disc level's) mesh; the ratio carries to the reference k
fem["navier_stokes"] = navier_stokes_ratios(fem_geometry(cell), p.fem, p.fluid, p.order,
                                            p.body_forces, p.navier_stokes, spacing=spacing,
                                            log=log)
io.write_json(smk.output.record, {"medium": cell.name, "porosity": cell.porosity, **fem})
