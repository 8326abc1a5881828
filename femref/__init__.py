"""FEM reference: gmsh periodic meshes (``mesh``), scikit-fem Taylor-Hood Stokes and steady
Navier-Stokes (``stokes``), post-processing and convergence studies of cells (``cells``), the
permeability of a porous medium and its raster ladder (``media``).

SI units; no Snakemake or plotting imports; never imports sphcore."""
