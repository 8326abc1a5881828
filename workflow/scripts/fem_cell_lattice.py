"""Snakemake job: FEM on a regular cell's solid as the SPH lattice at one resolution sees it
(its lattice points inside the obstacle, as pixels)."""

from femref.cells import solve_level
from porescale import io, jobs
from porescale.config import regular_cell
from porescale.geometry import ImageCell
from porescale.media import lattice_raster

smk = snakemake  # noqa: F821
log = jobs.setup_logging(smk.log[0])
p, m = smk.params, smk.params.mesh
cell = regular_cell(p.geometry, smk.wildcards.cell)
n = int(smk.wildcards.resolution)
dx = cell.lx / n
# pixel (j, i) of an ImageCell is centred at (i dx, j dx), the lattice point at
# ((i + 1/2) dx, (j + 1/2) dx): the staircase is the lattice's shifted by (dx/2, dx/2), which
# in a periodic cell changes nothing
staircase = ImageCell(lattice_raster(cell, n), dx, name=f"{cell.name}_lattice_n{n}",
                      close_diagonals=False)
sizes = {"size": min(m["max_size"], m["size_spacings"] * dx),
         "surface_size": m["surface_spacings"] * dx, "corner_size": m["corner_spacings"] * dx}
measures, _ = solve_level(staircase.as_periodic_cell(), sizes, m, p.fluid, p.body_force,
                          p.order)
log.info("%s staircase at %d: porosity %.6f (exact %.6f), %d DOFs: k = %.8g m^2 (%.1f s)",
         cell.name, n, staircase.porosity, cell.porosity, measures["dofs"],
         measures["k_darcy"], measures["wall_s"])
io.write_json(smk.output.record, {
    "cell": cell.name, "resolution": n, "porosity": staircase.porosity,
    "k_darcy": measures["k_darcy"], "u_superficial": measures["u_superficial"],
    "dofs": measures["dofs"], "wall_s": measures["wall_s"], "sizes": sizes,
})
