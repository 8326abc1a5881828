"""FEM permeability of a porous medium at unit body force (Stokes is linear in b, so every
body force of a Darcy sweep is this solution scaled).

Circles (a random medium): the exact discs at two mesh levels; the finer is reported.
Rasters (an image medium): the binarised image the SPH runs on (``k_pixels``) and the same
smoothed field thresholded on finer rasters, each twice the last; the rasters' k is
extrapolated (Richardson, refinement 2) to the smooth iso-line the SPH lattice samples, and
that is ``k_darcy``.

Geometries are what the mesher consumes (``PeriodicCell``: circles, or an image's pixel
rectangles); lengths in m, k in m^2, times in s.
"""

from .cells import mesh_level, richardson, solve_level

# each raster of the ladder has twice the pixels across of the one before
RASTER_REFINEMENT = 2.0


def medium_mesh_sizes(fem_cfg, spacing=None, refinement=1.0):
    """Global, surface and corner element sizes [m]: media.fem's, capped at 2, 1/2 and 1/10
    of the pixel ``spacing`` [m] (none: of media.fem.size), divided by ``refinement``."""
    px = spacing if spacing is not None else fem_cfg["size"]
    return {"size": min(fem_cfg["size"], 2.0 * px) / refinement,
            "surface_size": min(fem_cfg["surface_size"], 0.5 * px) / refinement,
            "corner_size": min(fem_cfg["corner_size"], 0.1 * px) / refinement}


def solve_medium(geometry, fem_cfg, fluid, order, spacing=None, refinement=1.0, log=None):
    """Measures (femref.cells.cell_measures and timings) of one medium at unit body force."""
    sizes = medium_mesh_sizes(fem_cfg, spacing, refinement)
    m, _ = solve_level(geometry, sizes, fem_cfg, fluid, 1.0, order)
    if log:
        log.info("%s: h %.3g m, %d DOFs: k = %.8g m^2 (mesh %.2f s, assembly %.2f s, solve "
                 "%.2f s)", geometry.name, sizes["size"], m["dofs"], m["k_darcy"],
                 m["mesh_s"], m["assembly_s"], m["solve_s"])
    return m


def raster_ladder(rasters, fem_cfg, fluid, order, log=None):
    """k of an image medium on its rasters, coarsest (the SPH's) first, extrapolated.

    rasters: (geometry, pixel size [m], pixels across) of each raster, each twice as fine
    as the one before. Returns the record's FEM entries: k_darcy (extrapolated), k_pixels
    (the coarsest raster's), k per raster, the observed order and the error estimate.
    """
    ladder = [solve_medium(geometry, fem_cfg, fluid, order, spacing=pixel, log=log)
              for geometry, pixel, _ in rasters]
    ks = [m["k_darcy"] for m in ladder]
    raster_order, k_smooth, k_err = richardson(ks, RASTER_REFINEMENT)
    coarse, fine = ladder[0], ladder[-1]
    pixels = [n for _, _, n in rasters]
    if log:
        log.info("%s: k on rasters %s = %s m^2; observed order %.2f, extrapolated %.6g m^2 "
                 "(estimated error %.2g m^2); the SPH's pixel image alone: %.6g m^2",
                 rasters[0][0].name, pixels, ", ".join(f"{k:.6g}" for k in ks),
                 raster_order, k_smooth, k_err, ks[0])
    return {"k_darcy": k_smooth, "k_pixels": ks[0], "k_rasters": ks, "rasters": pixels,
            "raster_order": raster_order, "k_extrapolation_error": k_err,
            "dofs": fine["dofs"], "dofs_pixels": coarse["dofs"],
            "k_level_rel_change": (ks[-1] - ks[-2]) / ks[-1],
            "u_superficial_per_force": k_smooth / fluid["kinematic_viscosity"],
            "wall_s": sum(m["wall_s"] for m in ladder),
            "force_balance_rel": fine["force_balance_rel"]}


def disc_levels(geometry, fem_cfg, fluid, order, log=None):
    """k of a medium of exact discs at media.fem's mesh and one media.fem.refinement finer;
    returns the record's FEM entries (the finer level's k_darcy, and the change to it)."""
    coarse = solve_medium(geometry, fem_cfg, fluid, order, log=log)
    fine = solve_medium(geometry, fem_cfg, fluid, order, refinement=fem_cfg["refinement"],
                        log=log)
    k_change = (fine["k_darcy"] - coarse["k_darcy"]) / fine["k_darcy"]
    if log:
        log.info("%s: k changes by %+.4f%% between the levels; the finer one is reported",
                 geometry.name, 100 * k_change)
    return {"k_darcy": fine["k_darcy"], "dofs": fine["dofs"], "h_min": fine["h_min"],
            "k_coarse": coarse["k_darcy"], "k_level_rel_change": k_change,
            "dofs_coarse": coarse["dofs"], "u_superficial_per_force": fine["u_superficial"],
            "wall_s": fine["wall_s"], "ladder_wall_s": coarse["wall_s"] + fine["wall_s"],
            "force_balance_rel": fine["force_balance_rel"]}


def shape_ladder(geometry, fem_cfg, fluid, order, levels=3, spacing=None, log=None):
    """k of a fixed geometry (exact shapes, or an image's pixel rectangles of size
    ``spacing`` [m]) on ``levels`` meshes, each media.fem.refinement finer than the one
    before, extrapolated (Richardson); returns the record's FEM entries."""
    ladder = [solve_medium(geometry, fem_cfg, fluid, order, spacing=spacing,
                           refinement=fem_cfg["refinement"] ** k, log=log)
              for k in range(levels)]
    ks = [m["k_darcy"] for m in ladder]
    mesh_order, k_ext, k_err = richardson(ks, fem_cfg["refinement"])
    fine = ladder[-1]
    if log:
        log.info("%s: k on %d mesh levels = %s m^2; observed order %.2f, extrapolated %.6g "
                 "m^2 (estimated error %.2g m^2)", geometry.name, levels,
                 ", ".join(f"{k:.6g}" for k in ks), mesh_order, k_ext, k_err)
    return {"k_darcy": k_ext, "k_ladder": ks, "ladder": [m["dofs"] for m in ladder],
            "observed_order": mesh_order, "k_extrapolation_error": k_err,
            "dofs": fine["dofs"], "k_level_rel_change": (ks[-1] - ks[-2]) / ks[-1],
            "u_superficial_per_force": k_ext / fluid["kinematic_viscosity"],
            "wall_s": sum(m["wall_s"] for m in ladder),
            "force_balance_rel": fine["force_balance_rel"]}


def navier_stokes_ratios(geometry, fem_cfg, fluid, order, body_forces, navier_stokes,
                         spacing=None, log=None):
    """k with inertia over k of Stokes on one mesh (media.fem's, capped by the pixel
    ``spacing``), at each body force [N/kg]: [{body_force, k_ratio, picard_iterations (the
    Navier-Stokes solve's iterations), wall_s}]. The ratio is a property of the flow, not of
    the mesh, to the mesh's accuracy, so it carries over to the extrapolated Stokes k."""
    sizes = medium_mesh_sizes(fem_cfg, spacing)
    meshed = mesh_level(geometry, sizes, fem_cfg, order)
    out = []
    for i, b in enumerate(body_forces):
        m, _ = solve_level(geometry, sizes, fem_cfg, fluid, b, order,
                           navier_stokes=navier_stokes, meshed=meshed)
        ratio = m["k_navier_stokes"] / m["k_darcy"]
        # the one mesh's time is the first force's
        wall_s = m["wall_s"] + m["navier_stokes_s"] - (m["mesh_s"] if i > 0 else 0.0)
        out.append({"body_force": float(b), "k_ratio": ratio, "dofs": m["dofs"],
                    "picard_iterations": m["picard_iterations"], "wall_s": wall_s})
        if log:
            log.info("%s: b = %g N/kg: k_NS / k_Stokes = %.6f (%d iterations, %d DOFs)",
                     geometry.name, b, ratio, m["picard_iterations"], m["dofs"])
    return out
