import numpy as np
import pytest

from femref.cells import cell_measures, profiles, richardson
from femref.mesh import mesh_cell, read_msh
import femref.media
import femref.stokes as stokes
from femref.stokes import (SparseSolver, periodic_map, solve_stokes, superficial_velocity,
                           velocity_on_points)
from porescale.geometry import (Circle, GeometryError, PeriodicCell, Rectangle, cylinder_cell,
                                square_cell)

NU = 1.0e-6
L = 1.0e-3


# one worker for the module: its FEM solution fixture is computed once
pytestmark = pytest.mark.xdist_group("femref")


@pytest.fixture(scope="module")
def cylinder_solution():
    cell = cylinder_cell(0.564e-3, L)
    mesh = mesh_cell(cell, 5e-5, 1.25e-5, 1.5e-4)
    return cell, mesh, solve_stokes(mesh.to_skfem(), L, L, NU, 0.2)


@pytest.mark.parametrize("flow", ["poiseuille", "couette"])
def test_channel_flows_are_exact(flow):
    channel = PeriodicCell(L, L, (), name="channel")
    mesh = mesh_cell(channel, L / 5, L / 5, L).to_skfem()
    rng = np.random.default_rng(4)
    pts = np.vstack([rng.uniform(0, L, 200), rng.uniform(0, L, 200)])
    if flow == "poiseuille":
        sol = solve_stokes(mesh, L, L, NU, 0.02, periodic_y=False)
        exact = 0.02 / (2 * NU) * pts[1] * (L - pts[1])
    else:
        sol = solve_stokes(mesh, L, L, NU, 0.0, periodic_y=False,
                           wall_speed=lambda x, y: np.where(y > 0.5 * L, 2.5e-3, 0.0))
        exact = 2.5e-3 * pts[1] / L
    u = velocity_on_points(sol, pts)
    assert np.max(np.abs(u - exact)) < 1e-9 * np.max(np.abs(exact))


def _cell_system():
    """The reduced Stokes matrix and right-hand side of a coarse cylinder cell."""
    cell = cylinder_cell(0.564e-3, L)
    mesh = mesh_cell(cell, 1e-4, 2.5e-5, 1.5e-4).to_skfem()
    captured = {}

    class Capture(SparseSolver):
        def __call__(self, f):
            captured.setdefault("K", self.K)
            captured.setdefault("f", f)
            return super().__call__(f)

    stokes.SparseSolver = Capture
    try:
        solve_stokes(mesh, L, L, NU, 0.2)
    finally:
        stokes.SparseSolver = SparseSolver
    return captured["K"], captured["f"]


def test_symmetric_mode_solve_matches_the_pivoted_lu():
    from scipy.sparse.linalg import splu

    K, f = _cell_system()
    solver = SparseSolver(K)
    x = solver(f)
    assert solver.method == "symmetric"
    assert np.linalg.norm(K @ x - f) <= stokes.RESIDUAL_TOLERANCE * np.linalg.norm(f)
    reference = splu(K, permc_spec="COLAMD").solve(f)
    # the two agree to the conditioning of the saddle-point system (measured 1e-9 to 1e-7)
    assert np.linalg.norm(x - reference) < 1e-6 * np.linalg.norm(reference)


@pytest.mark.parametrize("failure", ["singular", "residual"])
def test_solve_falls_back_to_the_pivoted_lu(monkeypatch, caplog, failure):
    # a factorization that fails, or one whose solve leaves a large residual (a tiny
    # diagonal pivot of the indefinite matrix), is replaced by COLAMD with pivoting
    K, f = _cell_system()
    real = stokes.splu

    def symmetric_fails(A, **kwargs):
        if kwargs.get("options", {}).get("SymmetricMode"):
            if failure == "singular":
                raise RuntimeError("Factor is exactly singular")
            lu = real(A, **kwargs)
            return type("Bad", (), {"solve": lambda self, b: 1.01 * lu.solve(b)})()
        return real(A, **kwargs)

    monkeypatch.setattr(stokes, "splu", symmetric_fails)
    with caplog.at_level("WARNING", logger="femref.stokes"):
        solver = SparseSolver(K)
        x = solver(f)
    assert solver.method == "colamd"
    assert "COLAMD" in caplog.text
    assert ("singular" if failure == "singular" else "relative residual") in caplog.text
    assert np.linalg.norm(K @ x - f) < 1e-10 * np.linalg.norm(f)


def test_a_solver_that_fell_back_keeps_the_pivoted_lu(monkeypatch, caplog):
    # the Navier-Stokes fixed point solves many right sides with one factorization: once
    # a symmetric-mode solve leaves a large residual, the later solves use COLAMD too
    K, f = _cell_system()
    real = stokes.splu

    def symmetric_bad(A, **kwargs):
        lu = real(A, **kwargs)
        if kwargs.get("options", {}).get("SymmetricMode"):
            return type("Bad", (), {"solve": lambda self, b: 1.01 * lu.solve(b)})()
        return lu

    monkeypatch.setattr(stokes, "splu", symmetric_bad)
    solver = SparseSolver(K)
    assert solver.method == "symmetric"
    with caplog.at_level("WARNING", logger="femref.stokes"):
        for rhs in (f, 2.0 * f):
            x = solver(rhs)
            assert np.linalg.norm(K @ x - rhs) < 1e-10 * np.linalg.norm(rhs)
    assert solver.method == "colamd"
    assert caplog.text.count("COLAMD") == 1


def test_periodic_dof_map_pairs_opposite_sides(cylinder_solution):
    _, _, sol = cylinder_solution
    basis = sol.basis_u
    comp = np.zeros(basis.N, dtype=np.int64)
    for k, idx in enumerate(basis.split_indices()):
        comp[idx] = k
    tol = 1e-9 * L
    reduced = periodic_map(basis.doflocs, comp, L, L, tol)
    x, y = basis.doflocs
    corner = ((np.abs(x) < tol) | (np.abs(x - L) < tol)) & ((np.abs(y) < tol) | (np.abs(y - L) < tol))
    for side, partner, along in ((np.abs(x - L) < tol, np.abs(x) < tol, 1),
                                 (np.abs(y - L) < tol, np.abs(y) < tol, 0)):
        side, partner = side & ~corner, partner & ~corner
        assert side.sum() > 0 and side.sum() == partner.sum()
        for i in np.flatnonzero(side):
            same = np.flatnonzero(partner & (reduced == reduced[i]))
            # exactly one partner, of the same component, at the same position along the side
            assert len(same) == 1 and comp[same[0]] == comp[i]
            assert abs(basis.doflocs[along, same[0]] - basis.doflocs[along, i]) < tol
    # the four corners are one DOF per component
    for k in (0, 1):
        assert corner[comp == k].sum() == 4
        assert len(np.unique(reduced[corner & (comp == k)])) == 1


def test_flux_is_the_same_through_the_outlet_and_the_middle(cylinder_solution):
    cell, _, sol = cylinder_solution
    y = np.linspace(0, L, 4001)
    fluxes = []
    for x0 in (0.0, 0.5 * L):
        pts = np.vstack([np.full_like(y, x0), y])
        u = velocity_on_points(sol, pts, cell.solid_mask(*pts))
        fluxes.append(np.trapezoid(u, y))
    # Taylor-Hood conserves mass weakly: the fluxes agree up to the discretisation error,
    # measured 8e-5 relative at this mesh (3e-4 at twice the element size)
    assert fluxes[0] == pytest.approx(fluxes[1], rel=2e-4)
    assert fluxes[0] == pytest.approx(superficial_velocity(sol) * L, rel=2e-4)


def test_force_balance_and_porosity(cylinder_solution):
    cell, _, sol = cylinder_solution
    m = cell_measures(sol, cell)
    assert m["force_balance_rel"] < 1e-10
    assert m["porosity_mesh"] == pytest.approx(cell.porosity, rel=1e-6)   # curved P2 edges
    assert sol.timings["solver"] == "symmetric"      # no fallback on a regular cell


def test_linear_scaling_with_body_force(cylinder_solution):
    cell, mesh, sol = cylinder_solution
    direct = solve_stokes(mesh.to_skfem(), L, L, NU, 0.6)
    assert np.allclose(sol.scaled(0.6).u, direct.u, rtol=1e-10, atol=1e-16)
    assert superficial_velocity(direct) == pytest.approx(3 * superficial_velocity(sol),
                                                         rel=1e-12)


def test_navier_stokes_close_to_stokes_at_low_reynolds(cylinder_solution):
    cell, mesh, sol = cylinder_solution
    ns = solve_stokes(mesh.to_skfem(), L, L, NU, 0.2, navier_stokes=True)
    assert 1 <= ns.iterations < 30
    rel = superficial_velocity(ns) / superficial_velocity(sol) - 1.0
    assert -0.01 < rel < 0.0       # inertia lowers the flux slightly at Re ~ 1.6
    with pytest.raises(ValueError, match="Stokes"):
        ns.scaled(0.4)


def test_navier_stokes_fixed_point_and_newton_reach_the_same_solution(cylinder_solution,
                                                                      monkeypatch):
    # the fixed-point iteration on the factorized Stokes operator alone (a contraction
    # bound of inf), and Newton's iterations after its first two steps (a bound of 0: the
    # first step compares with inf, 0 x inf is NaN, so it cannot switch before the
    # second), converge to the same discrete solution; Newton
    # in fewer iterations (each a factorization), the fixed point in cheap triangular solves
    cell, mesh, sol = cylinder_solution
    sk = mesh.to_skfem()
    runs = {}
    for name, contraction in (("fixed_point", np.inf), ("newton", 0.0)):
        monkeypatch.setattr(stokes, "FROZEN_CONTRACTION", contraction)
        runs[name] = solve_stokes(sk, L, L, NU, 0.2, navier_stokes=True)
    assert superficial_velocity(runs["fixed_point"]) == pytest.approx(
        superficial_velocity(runs["newton"]), rel=1e-9)
    assert runs["newton"].iterations < runs["fixed_point"].iterations
    assert runs["newton"].reaction_x == pytest.approx(runs["fixed_point"].reaction_x,
                                                      rel=1e-9)


def test_sangani_acrivos_point():
    # c = 0.2: F/(mu U) = 51.53 (Sangani & Acrivos 1982, Table 1); coarse mesh, 0.2%
    from porescale.geometry import cylinder_for_solid_fraction

    cell = cylinder_for_solid_fraction(0.2, L)
    sol = solve_stokes(mesh_cell(cell, 1e-4, 2.5e-5, 1.5e-4).to_skfem(), L, L, NU, 1.0)
    k = NU * superficial_velocity(sol) / 1.0
    assert L**2 / k == pytest.approx(51.53, rel=2e-3)


def test_msh_round_trip(tmp_path):
    cell = square_cell(0.5e-3, L)
    path = tmp_path / "square.msh"
    mesh = mesh_cell(cell, 2e-4, 5e-5, 1.5e-4, msh_path=path)
    back = read_msh(path, L, L)
    assert back.triangles.shape == mesh.triangles.shape
    assert np.allclose(np.sort(back.points, axis=0), np.sort(mesh.points, axis=0), atol=1e-15)


def test_profiles_are_zero_inside_the_solid(cylinder_solution):
    cell, _, sol = cylinder_solution
    prof = profiles(sol, cell, 101)
    inside = cell.solid_mask(np.full(101, 0.5 * L), prof["y"])
    assert inside.any() and np.all(prof["mid"][inside] == 0.0)
    assert np.all(prof["outlet"] > 0.0)


def test_richardson_recovers_order():
    h = np.array([1.0, 0.5, 0.25])
    order, ext, err = richardson(list(2.0 + 0.3 * h**2), 2.0)
    assert order == pytest.approx(2.0) and ext == pytest.approx(2.0) and err > 0
    order, ext, err = richardson([1.0, 1.1, 1.05], 2.0)    # non-monotone: order undefined
    assert np.isnan(order) and ext == 1.05 and err == pytest.approx(0.05)
    # increments that barely shrink (order 0.02, a sample's raster ladder, D53): no
    # extrapolation to a value far outside the ladder, the finest with a bounded error
    order, ext, err = richardson([1.0577, 1.10522, 1.15213], 2.0)
    assert order < 0.5 and ext == 1.15213
    assert err == pytest.approx(0.04691 / (2**0.5 - 1), rel=1e-3)


def test_overlapping_solids_rejected():
    with pytest.raises(GeometryError, match="overlap"):
        PeriodicCell(L, L, (Circle(0.4e-3, 0.5e-3, 0.2e-3), Circle(0.6e-3, 0.5e-3, 0.2e-3)))
    # overlap through the periodic edge counts too
    with pytest.raises(GeometryError, match="overlap"):
        PeriodicCell(L, L, (Circle(0.05e-3, 0.5e-3, 0.1e-3), Circle(0.95e-3, 0.5e-3, 0.1e-3)))


def test_porosity_out_of_range_rejected():
    with pytest.raises(GeometryError, match="spans a whole period"):
        PeriodicCell(L, L, (Rectangle(0.0, 0.2e-3, L, 0.4e-3),))
    with pytest.raises(GeometryError, match="radius"):
        PeriodicCell(L, L, (Circle(0.5e-3, 0.5e-3, 0.0),))


def test_gmsh_failure_named():
    # a circle tangent to the left side splits it at one point, while the right side stays
    # whole: the sides cannot be made periodic, and the error says so
    cell = PeriodicCell(L, L, (Circle(0.2e-3, 0.5e-3, 0.2e-3),), name="tangent")
    with pytest.raises(GeometryError, match="cannot be made periodic"):
        mesh_cell(cell, 1e-4, 2.5e-5, 1.5e-4)
    with pytest.raises(GeometryError, match="positive"):
        mesh_cell(square_cell(0.5e-3, L), -1.0, 1e-5, 1e-4)


def test_porosity_zero_rejected():
    h = 0.5 * L
    tiles = tuple(Rectangle(i * h, j * h, (i + 1) * h, (j + 1) * h) for i in (0, 1) for j in (0, 1))
    with pytest.raises(GeometryError, match="porosity 0 is not allowed"):
        PeriodicCell(L, L, tiles)


def test_vtu_export_round_trip(cylinder_solution, tmp_path):
    import meshio

    from femref.stokes import write_vtu

    _, mesh, sol = cylinder_solution
    path = tmp_path / "cylinder.vtu"
    write_vtu(sol, path)
    back = meshio.read(path)
    assert back.points.shape[0] == mesh.points.shape[0]
    (ux, bx), _ = sol.basis_u.split(sol.u)
    nodes = np.concatenate([bx.nodal_dofs[0], bx.facet_dofs[0]])
    # each VTU point sits at the DOF whose value it carries
    assert np.allclose(back.points[:, :2], bx.doflocs[:, nodes].T, rtol=0, atol=1e-15)
    assert np.array_equal(back.point_data["velocity"][:, 0], ux[nodes])
    assert np.all(np.isfinite(back.point_data["pressure"]))


def test_raster_ladder_extrapolates_to_the_smooth_medium(monkeypatch):
    # k on rasters of pixel size h with a second-order staircase error: k = k0 (1 - 3 h^2 / L^2)
    def solve_level(geometry, sizes, fem_cfg, fluid, body_force, order):
        k = 1e-10 * (1.0 - 3.0 * (geometry.lx / L) ** 2)
        return {"k_darcy": k, "dofs": 1, "mesh_s": 0.0, "assembly_s": 0.0, "solve_s": 0.0,
                "wall_s": 1.0, "force_balance_rel": 0.0}, None

    monkeypatch.setattr(femref.media, "solve_level", solve_level)
    fem_cfg = {"size": 5e-5, "surface_size": 2.5e-5, "corner_size": 5e-6}
    rasters = [(PeriodicCell(L / 2**k, L / 2**k, (), name="medium"), L / 32 / 2**k, 32 * 2**k)
               for k in range(3)]
    fem = femref.media.raster_ladder(rasters, fem_cfg, {"kinematic_viscosity": NU}, 2)
    assert fem["raster_order"] == pytest.approx(2.0)
    assert fem["k_darcy"] == pytest.approx(1e-10)
    assert fem["k_pixels"] == fem["k_rasters"][0] and fem["rasters"] == [32, 64, 128]
    assert fem["u_superficial_per_force"] == pytest.approx(1e-10 / NU)
    assert fem["wall_s"] == 3.0


def test_medium_mesh_sizes_follow_the_pixels():
    fem_cfg = {"size": 5e-5, "surface_size": 2.5e-5, "corner_size": 5e-6}
    assert femref.media.medium_mesh_sizes(fem_cfg) == fem_cfg
    fine = femref.media.medium_mesh_sizes(fem_cfg, spacing=1e-5, refinement=2.0)
    assert fine == pytest.approx({"size": 1e-5, "surface_size": 2.5e-6, "corner_size": 5e-7})
