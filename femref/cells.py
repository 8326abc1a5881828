"""Cell-level FEM studies: measures of a solved cell, velocity profiles, mesh-convergence
ladders with Richardson extrapolation, and the square-array porosity sweep.

Definitions (SI):
  U (superficial)  = (1 / cell area) int_fluid u_x dA,    u_intrinsic = U / porosity,
  k_darcy          = nu U / b   (b the body force per unit mass on the fluid),
  Reynolds number  = u_intrinsic g / nu with g the narrowest gap between solids,
  Sangani-Acrivos drag F / (mu U) = L^2 / k for a square array of period L (their drag is
  the mean pressure gradient times the whole cell area, F = G L^2, with G = rho b).
"""

import math
import time

import numpy as np

from porescale.geometry import narrowest_gap

from .mesh import mesh_cell
from .stokes import (fluid_area, peak_speed, solve_stokes, superficial_velocity,
                     velocity_on_points)


def level_sizes(mesh_cfg, levels, refinement):
    """Global, surface and corner element sizes [m] of each level, coarsest first."""
    out = []
    for k in range(levels):
        size = mesh_cfg["base_size"] / refinement**k
        surface = mesh_cfg["surface_ratio"] * size
        out.append({"size": size, "surface_size": surface,
                    "corner_size": mesh_cfg["corner_ratio"] * surface})
    return out


def mesh_level(cell, sizes, mesh_cfg, order=2, msh_path=None):
    """(gmsh mesh, scikit-fem mesh) of one level (:func:`femref.mesh.mesh_cell`)."""
    mesh = mesh_cell(cell, sizes["size"], sizes["surface_size"], mesh_cfg["surface_distance"],
                     sizes["corner_size"], order=order, msh_path=msh_path)
    return mesh, mesh.to_skfem()


def solve_level(cell, sizes, mesh_cfg, fluid, body_force, order=2, navier_stokes=None,
                msh_path=None, meshed=None):
    """Mesh and solve one level; returns (measures dict, StokesSolution). ``meshed``: the
    level's :func:`mesh_level`, when several body forces are solved on one mesh (then
    ``msh_path`` is not used: the mesh exists)."""
    mesh, sk = meshed or mesh_level(cell, sizes, mesh_cfg, order, msh_path)
    sol = solve_stokes(sk, cell.lx, cell.ly, fluid["kinematic_viscosity"], body_force)
    measures = cell_measures(sol, cell)
    measures.update(size=sizes["size"], surface_size=sizes["surface_size"],
                    h_min=mesh.h_min, h_max=mesh.h_max, triangles=mesh.n_triangles,
                    mesh_s=mesh.mesh_s, assembly_s=sol.timings["assembly_s"],
                    solve_s=sol.timings["solve_s"], linear_solver=sol.timings["solver"])
    measures["wall_s"] = measures["mesh_s"] + measures["assembly_s"] + measures["solve_s"]
    if navier_stokes is not None:
        t0 = time.perf_counter()
        ns = solve_stokes(sk, cell.lx, cell.ly, fluid["kinematic_viscosity"], body_force,
                          navier_stokes=True, tol_picard=navier_stokes["picard_tolerance"],
                          max_picard=navier_stokes["max_iterations"])
        u_ns = superficial_velocity(ns)
        measures.update(k_navier_stokes=fluid["kinematic_viscosity"] * u_ns / body_force,
                        u_superficial_navier_stokes=u_ns, picard_iterations=ns.iterations,
                        navier_stokes_s=time.perf_counter() - t0)
    return measures, sol


def cell_measures(sol, cell):
    """Mean velocities, permeability, Reynolds number, force balance of a solved cell."""
    u_s = superficial_velocity(sol)
    area = fluid_area(sol)
    phi_mesh = area / (cell.lx * cell.ly)
    u_i = u_s / cell.porosity
    gap = narrowest_gap(cell) if len(cell.solids) else min(cell.lx, cell.ly)
    body_on_fluid = sol.body_force * area
    return {
        "dofs": sol.dofs, "porosity": cell.porosity, "porosity_mesh": phi_mesh,
        "body_force": sol.body_force,
        "u_superficial": u_s, "u_intrinsic": u_i,
        "k_darcy": sol.viscosity * u_s / sol.body_force,
        "reynolds": u_i * gap / sol.viscosity, "reynolds_length": gap,
        # discrete force balance: walls' x-reaction + body force on the fluid = 0
        "force_balance_rel": abs(sol.reaction_x + body_on_fluid) / body_on_fluid,
    }


def profiles(sol, cell, n_points):
    """u_x(y) [m/s] on x = L/2 and on the outlet x = L (= x = 0 by periodicity)."""
    y = np.linspace(0.0, cell.ly, n_points)
    out = {"y": y}
    for name, x0 in (("mid", 0.5 * cell.lx), ("outlet", 0.0)):
        pts = np.vstack([np.full_like(y, x0), y])
        out[name] = velocity_on_points(sol, pts, cell.solid_mask(pts[0], pts[1]))
    return out


# below this observed order the increments barely shrink: the ladder is not extrapolated
MIN_ORDER = 0.5


def richardson(values, refinement):
    """Observed order and extrapolated value from the three finest of a ladder.

    values: quantity on successively refined meshes (size ratio ``refinement``). Returns
    (order, extrapolated, error estimate of the finest). Below an observed order of
    MIN_ORDER the finest value is returned, with the error the remaining increments would
    add at that order, |d2| / (r^MIN_ORDER - 1). If the last two differences do not
    shrink monotonically, the order is undefined (nan) and the finest value is returned with
    the last difference as its error estimate.
    """
    if len(values) < 3:
        raise ValueError("Richardson extrapolation needs at least three levels")
    f1, f2, f3 = values[-3:]
    d1, d2 = f2 - f1, f3 - f2
    if d2 == 0.0:
        return math.inf, f3, 0.0
    if d1 == 0.0 or d1 * d2 < 0.0 or abs(d2) >= abs(d1):
        return math.nan, f3, abs(d2)
    order = math.log(abs(d1 / d2)) / math.log(refinement)
    if order < MIN_ORDER:
        return order, f3, abs(d2) / (refinement**MIN_ORDER - 1.0)
    extrapolated = f3 + d2 / (refinement**order - 1.0)
    return order, extrapolated, abs(extrapolated - f3)


def convergence_ladder(cell, fem_cfg, fluid, body_force, profile_points=201,
                       msh_pattern=None, log=None):
    """Solve every level; extrapolate k; choose the coarsest level within the accepted error.

    A level is accepted when its k is within ``accept_rel_error`` of the Richardson value and
    its u_x(y) profiles (both lines) within the same relative L2 distance of the finest
    level's. Returns (summary dict, chosen-level StokesSolution, chosen-level profiles).
    """
    sizes = level_sizes(fem_cfg["mesh"], fem_cfg["levels"], fem_cfg["refinement"])
    levels, solutions = [], []
    for k, s in enumerate(sizes):
        path = msh_pattern.format(level=k) if msh_pattern else None
        measures, sol = solve_level(cell, s, fem_cfg["mesh"], fluid, body_force,
                                    fem_cfg["order"], msh_path=path)
        measures["level"] = k
        levels.append(measures)
        solutions.append((sol, profiles(sol, cell, profile_points)))
        if log:
            log.info("%s level %d: size %.3g m, %d DOFs, k = %.8g m^2 (mesh %.2f s, "
                     "assembly %.2f s, solve %.2f s)", cell.name, k, s["size"],
                     measures["dofs"], measures["k_darcy"], measures["mesh_s"],
                     measures["assembly_s"], measures["solve_s"])
    ks = [lv["k_darcy"] for lv in levels]
    order, k_ext, err = richardson(ks, fem_cfg["refinement"])
    finest = np.concatenate([solutions[-1][1]["mid"], solutions[-1][1]["outlet"]])
    for lv, (_, prof) in zip(levels, solutions):
        lv["k_rel_error"] = abs(lv["k_darcy"] - k_ext) / abs(k_ext)
        here = np.concatenate([prof["mid"], prof["outlet"]])
        lv["profile_rel_error"] = float(np.linalg.norm(here - finest) / np.linalg.norm(finest))
    accept = fem_cfg["accept_rel_error"]
    chosen = next((lv["level"] for lv in levels[:-1] if lv["k_rel_error"] <= accept
                   and lv["profile_rel_error"] <= accept), None)
    if chosen is None:
        raise RuntimeError(
            f"{cell.name}: no mesh level below the finest has k within fem.accept_rel_error "
            f"= {accept} of the extrapolated {k_ext:.6g} m^2 and profiles within it of the "
            f"finest level (k errors {[round(lv['k_rel_error'], 6) for lv in levels]}, "
            f"profile errors {[round(lv['profile_rel_error'], 6) for lv in levels]}); add "
            f"levels or refine fem.mesh.base_size")
    sol, prof = solutions[chosen]
    return ({"levels": levels, "observed_order": order, "k_extrapolated": k_ext,
             "k_extrapolation_error": err, "chosen_level": chosen,
             "accept_rel_error": accept}, sol, prof)


def square_array_sweep(solid_fractions, fem_cfg, fluid, level, cell_size, body_force=1.0,
                       navier_stokes=None, log=None):
    """k [m^2] and Sangani-Acrivos drag F/(mu U) = L^2 / k of square cylinder arrays, solved
    at ``body_force`` [N/kg]; the Stokes solution's peak speed [m/s] and pore Reynolds
    number; with ``navier_stokes`` (the fem.navier_stokes settings) also k with inertia at
    that body force."""
    from porescale.geometry import cylinder_for_solid_fraction

    sizes = level_sizes(fem_cfg["mesh"], level + 1, fem_cfg["refinement"])[level]
    rows = []
    for c in solid_fractions:
        cell = cylinder_for_solid_fraction(c, cell_size)
        # the narrowest gap shrinks fast with c: keep a few elements across it
        gap = narrowest_gap(cell)
        s = dict(sizes)
        s["size"] = min(s["size"], gap / 4.0)
        s["surface_size"] = min(s["surface_size"], gap / 16.0)
        measures, sol = solve_level(cell, s, fem_cfg["mesh"], fluid, body_force,
                                    fem_cfg["order"], navier_stokes=navier_stokes)
        drag = cell_size**2 / measures["k_darcy"]
        rows.append({"solid_fraction": c, "k_darcy": measures["k_darcy"],
                     "k_over_L2": measures["k_darcy"] / cell_size**2, "drag": drag,
                     "body_force": body_force, "peak_speed": peak_speed(sol),
                     "reynolds": measures["reynolds"], "narrowest_gap": gap,
                     "dofs": measures["dofs"], "wall_s": measures["wall_s"]})
        if navier_stokes is not None:
            rows[-1].update(k_navier_stokes=measures["k_navier_stokes"],
                            inertia_rel_diff=measures["k_navier_stokes"]
                            / measures["k_darcy"] - 1.0,
                            picard_iterations=measures["picard_iterations"])
        if log:
            log.info("square array c = %.3g: k/L^2 = %.6g, F/(mu U) = %.6g (%d DOFs)%s", c,
                     rows[-1]["k_over_L2"], drag, measures["dofs"],
                     f"; with inertia at b = {body_force:g} N/kg (Re {measures['reynolds']:.2f}) "
                     f"{100 * rows[-1]['inertia_rel_diff']:+.3f}%"
                     if navier_stokes is not None else "")
    return rows
