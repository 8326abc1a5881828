"""Taylor-Hood P2/P1 Stokes (and steady Navier-Stokes) on a doubly periodic fluid mesh.

Solves, in kinematic form (pressure q = p / rho [m^2/s^2]),
    -nu lap u + (u . grad) u + grad q = b e_x,   div u = 0   in the fluid,
    u = 0 on solid surfaces, u and q periodic in x and y,
with ``ElementVector(ElementTriP2())`` velocities and ``ElementTriP1()`` pressures.

Periodicity: every DOF is keyed by (component, x mod lx, y mod ly) from its location, so the
vertex and edge DOFs on x = lx become the DOFs on x = 0 at the same y, and the four corners
one DOF. That works because gmsh's ``setPeriodic`` makes the nodes on opposite sides match.
A sparse 0/1 matrix P maps the reduced (periodic) unknowns to the full ones, and the system
solved is P^T K P. The constant pressure of a fully periodic cell is fixed by pinning one
pressure DOF; the mean pressure is removed afterwards.

Stokes is linear in b: ``solve_stokes`` solves once for the unit problem (nu = 1, b = 1) and
scales, u = (b / nu) u_1 and q = b q_1, so a sweep over body forces costs no extra solve.
"""

import logging
import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu
from skfem import (Basis, BilinearForm, ElementTriP1, ElementTriP2, ElementVector,
                   Functional, LinearForm, asm, bmat)
from skfem.helpers import dot, grad, mul
from skfem.models.general import divergence
from skfem.models.poisson import vector_laplace


log = logging.getLogger(__name__)

# a solve whose relative residual ||K x - f|| / ||f|| exceeds this is redone with the
# partially pivoted factorization. Measured on the cells' ladders (659-11,555 DOFs): COLAMD
# 7.6e-15 to 1.2e-13, the symmetric mode refined once 2.3e-15 to 2.7e-14
RESIDUAL_TOLERANCE = 1.0e-10


class SparseSolver:
    """Solves K x = f for the reduced (square, sparse) Stokes matrix K, factorized once;
    ``method`` names the factorization in use.

    The Stokes matrix is symmetric and indefinite (a zero pressure block). SuperLU in its
    symmetric mode (a minimum-degree ordering of K + K^T, diagonal pivots) has half the fill
    of the COLAMD ordering with partial pivoting: the Berea model's 207k-DOF raster 2.5e7
    against 5.3e7 nonzeros in L + U, 2.0-2.6 s against 5.2-5.8 s, the same k to 9 digits.
    Diagonal pivots are not guaranteed for an indefinite matrix (a zero or tiny pivot would
    show as a large residual), so every solve is checked, refined once, and redone with
    COLAMD and partial pivoting (kept for the later solves) when its residual stays above
    RESIDUAL_TOLERANCE or the factorization fails. (With a pivot threshold of 0.01 instead
    of 0 the factorization pivoted off the diagonal and lost the ordering: not done in 300 s
    for the same matrix.)
    """

    def __init__(self, K):
        self.K = K
        try:
            self.lu = splu(K, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0,
                           options={"SymmetricMode": True})
            self.method = "symmetric"
        except RuntimeError as err:            # SuperLU: a zero pivot, "exactly singular"
            self._partial_pivoting(str(err))

    def _partial_pivoting(self, reason):
        log.warning("symmetric-mode LU refused (%s): solving with COLAMD and partial "
                    "pivoting", reason)
        self.lu = splu(self.K, permc_spec="COLAMD")
        self.method = "colamd"

    def __call__(self, f):
        norm_f = float(np.linalg.norm(f))
        if norm_f == 0.0:
            return np.zeros_like(f)
        if self.method == "colamd":
            return self.lu.solve(f)
        x = self.lu.solve(f)
        x += self.lu.solve(f - self.K @ x)       # one step of iterative refinement
        relative = float(np.linalg.norm(self.K @ x - f)) / norm_f
        if np.isfinite(relative) and relative <= RESIDUAL_TOLERANCE:
            return x
        self._partial_pivoting(f"relative residual {relative:.3g}")
        return self.lu.solve(f)


@dataclass
class StokesSolution:
    """A solved cell: bases, DOF vectors and what was measured (SI units)."""

    mesh: object                 # scikit-fem mesh
    basis_u: Basis
    basis_p: Basis
    u: np.ndarray                # full velocity DOFs [m/s] at the solved body force
    p: np.ndarray                # full kinematic pressure DOFs [m^2/s^2], zero mean
    viscosity: float             # nu [m^2/s]
    body_force: float            # b [N/kg]
    lx: float
    ly: float
    dofs: int                    # unknowns of the reduced (periodic) system
    timings: dict = field(default_factory=dict)   # assembly_s, solve_s
    iterations: int = 0          # Navier-Stokes iterations (_navier_stokes), 0 for Stokes
    reaction_x: float = 0.0      # x-force of the walls on the fluid per unit depth [N/m / rho]
    scalable: bool = True        # Stokes with fixed walls: u is proportional to b

    def scaled(self, body_force):
        """The Stokes solution at another body force (exact by linearity)."""
        if not self.scalable:
            raise ValueError("only a Stokes solution with fixed walls scales with the body "
                             "force (this one is Navier-Stokes or has moving walls)")
        f = body_force / self.body_force
        return StokesSolution(self.mesh, self.basis_u, self.basis_p, self.u * f, self.p * f,
                              self.viscosity, body_force, self.lx, self.ly, self.dofs,
                              dict(self.timings), 0, self.reaction_x * f, True)


def periodic_map(doflocs, components, lx, ly, tol, periodic_y=True):
    """Reduced index of every DOF: DOFs at periodic copies of one location share an index."""
    x = doflocs[0].copy()
    y = doflocs[1].copy()
    x[np.abs(x - lx) < tol] = 0.0
    if periodic_y:
        y[np.abs(y - ly) < tol] = 0.0
    keys = np.column_stack([components, np.round(x / tol).astype(np.int64),
                            np.round(y / tol).astype(np.int64)])
    _, reduced = np.unique(keys, axis=0, return_inverse=True)
    return reduced.ravel()


def _prolongation(reduced):
    n = reduced.size
    return sp.csr_matrix((np.ones(n), (np.arange(n), reduced)), shape=(n, reduced.max() + 1))


def wall_facets(mesh, lx, ly, tol, periodic_y=True):
    """Boundary facets that are walls: solid surfaces, plus y = 0 and y = ly if not periodic."""
    facets = mesh.boundary_facets()
    mid = mesh.p[:, mesh.facets[:, facets]].mean(axis=1)
    on_side = (np.abs(mid[0]) < tol) | (np.abs(mid[0] - lx) < tol)
    if periodic_y:
        on_side |= (np.abs(mid[1]) < tol) | (np.abs(mid[1] - ly) < tol)
    return facets[~on_side]


@BilinearForm
def _convection(u, v, w):
    return dot(mul(grad(u), w["w"]), v)


@BilinearForm
def _convection_transposed(u, v, w):
    """(u . grad) w . v: the convection's other half in its linearisation about w."""
    return dot(mul(grad(w["w"]), u), v)


@LinearForm
def _convection_load(v, w):
    """(w . grad) w . v: the convection term at the velocity w, i.e. _convection applied
    to w itself."""
    return dot(mul(grad(w["w"]), w["w"]), v)


@LinearForm
def _body_force_x(v, w):
    return v[0]


@Functional
def _velocity_x(w):
    return w["u"][0]


# the frozen-operator iteration's largest accepted ratio of successive changes; above it
# (a flow whose inertia is not small) the solve goes on with Newton iterations
FROZEN_CONTRACTION = 0.5


def _navier_stokes(basis_u, viscosity, body_force, P, f_u, solve, system, tol, max_iterations):
    """Steady Navier-Stokes DOFs at viscosity nu [m^2/s] and body force b [N/kg]: (full,
    residual, linear solver, iterations).

    First a fixed-point iteration on the Stokes operator, factorized once, with the
    convection c(u_k, u_k) = (u_k . grad) u_k on the right side: every iteration is two
    solves with the one factorization (one of them the refinement step), and it converges
    at a rate of about the Reynolds number. Where successive changes shrink by less than
    FROZEN_CONTRACTION it goes on with Newton iterations (the convection linearised about
    the last velocity, a factorization each), which converge quadratically; a fixed-point
    step that grew the change is dropped, so Newton starts from the better iterate. Both
    end once the relative velocity change is below ``tol``; the residual is that of the
    Navier-Stokes equations at the result (its wall rows are the walls' reaction).
    ``solve(nu, b, convection, load)`` and ``system(nu, b)`` are :func:`solve_stokes`'s
    linear solves; ``P`` its periodic prolongation, ``f_u`` the unit body-force vector."""
    n_velocity = basis_u.N
    K, solver, solve_with = system(viscosity, body_force)
    full = solve_with(np.zeros(n_velocity))
    previous = np.inf
    newton = False
    change = np.inf
    method = None
    for iteration in range(1, max_iterations + 1):
        w = basis_u.interpolate(full[:n_velocity])
        if newton:
            # c(u, u) ~ c(w, u) + c(u, w) - c(w, w) about the last velocity w
            jacobian = asm(_convection, basis_u, w=w) + asm(_convection_transposed, basis_u,
                                                            w=w)
            new, _, method = solve(viscosity, body_force, jacobian,
                                   -asm(_convection_load, basis_u, w=w))
        else:
            new = solve_with(asm(_convection_load, basis_u, w=w))
        change = np.linalg.norm(new[:n_velocity] - full[:n_velocity]) / max(
            np.linalg.norm(new[:n_velocity]), 1e-300)
        if change < tol:
            full = new
            load = asm(_convection_load, basis_u, w=basis_u.interpolate(full[:n_velocity]))
            rhs = np.concatenate([body_force * f_u - load, np.zeros(full.size - n_velocity)])
            residual = P.T @ (K @ full) - P.T @ rhs
            return full, residual, method or solver.method, iteration
        if not newton and change > FROZEN_CONTRACTION * previous:
            newton = True
            if change > previous:      # the fixed point diverges: keep the last iterate
                new = full
        full = new
        previous = change
    raise RuntimeError(f"Navier-Stokes iteration did not converge in {max_iterations} "
                       f"iterations (last relative change {change:.3g})")


def solve_stokes(mesh, lx, ly, viscosity, body_force, navier_stokes=False, tol_picard=1e-10,
                 max_picard=50, periodic_y=True, wall_speed=None):
    """Solve the periodic cell; ``mesh`` is a scikit-fem mesh of the fluid [m].

    For Stokes the unit problem is solved and scaled to (viscosity, body_force); with
    ``navier_stokes`` the steady Navier-Stokes problem is solved at the physical values by
    :func:`_navier_stokes` until the relative velocity change is below tol_picard, in at
    most max_picard iterations. ``periodic_y = False`` makes
    y = 0 and y = ly walls (a channel); ``wall_speed(x, y)`` [m/s] then prescribes u_x on
    the walls (a moving plate), and the problem is solved at the physical values.
    """
    tol = 1e-9 * max(lx, ly)
    t0 = time.perf_counter()
    element_u = ElementVector(ElementTriP2())
    basis_u = Basis(mesh, element_u, intorder=4)
    basis_p = basis_u.with_element(ElementTriP1())
    A = asm(vector_laplace, basis_u)
    B = asm(divergence, basis_u, basis_p)
    f_u = asm(_body_force_x, basis_u)
    comp = np.zeros(basis_u.N, dtype=np.int64)
    for k, idx in enumerate(basis_u.split_indices()):
        comp[idx] = k
    red_u = periodic_map(basis_u.doflocs, comp, lx, ly, tol, periodic_y)
    red_p = periodic_map(basis_p.doflocs, np.zeros(basis_p.N, np.int64), lx, ly, tol,
                         periodic_y)
    P = sp.block_diag([_prolongation(red_u), _prolongation(red_p)], format="csr")
    n_u = red_u.max() + 1
    wall_dofs = basis_u.get_dofs(wall_facets(mesh, lx, ly, tol, periodic_y)).flatten()
    fixed = np.unique(np.concatenate([red_u[wall_dofs], [n_u + red_p[0]]]))
    n_red = P.shape[1]
    free = np.setdiff1d(np.arange(n_red), fixed)
    prescribed = np.zeros(n_red)
    if wall_speed is not None:
        x_wall = wall_dofs[comp[wall_dofs] == 0]
        prescribed[red_u[x_wall]] = wall_speed(*basis_u.doflocs[:, x_wall])
    assembly_s = time.perf_counter() - t0

    def system(nu, b, convection=None):
        """(K, solver, solve_with): the full matrix at viscosity nu [m^2/s], with the
        convection matrix if given, its reduced free block factorized once
        (:class:`SparseSolver`), and solve_with(load) -> the full DOFs for the momentum
        right side b f - load [N/kg] (load: full velocity DOFs)."""
        K = bmat([[nu * A if convection is None else nu * A + convection, -B.T],
                  [-B, None]], "csc")
        Kr = (P.T @ K @ P).tocsc()
        solver = SparseSolver(Kr[free][:, free])
        coupling = Kr[free][:, fixed]

        def solve_with(load):
            fr = P.T @ np.concatenate([b * f_u - load, np.zeros(basis_p.N)])
            x = prescribed.copy()
            x[free] = solver(fr[free] - coupling @ x[fixed])
            return P @ x
        return K, solver, solve_with

    def solve(nu, b, convection=None, load=None):
        """(full DOFs, residual, linear solver) of one :func:`system` and right side."""
        K, solver, solve_with = system(nu, b, convection)
        load = np.zeros(basis_u.N) if load is None else load
        full = solve_with(load)
        residual = P.T @ (K @ full) - P.T @ np.concatenate([b * f_u - load,
                                                            np.zeros(basis_p.N)])
        return full, residual, solver.method

    t1 = time.perf_counter()
    iterations = 0
    scale_u = scale_p = 1.0
    if navier_stokes:
        full, residual, method, iterations = _navier_stokes(
            basis_u, viscosity, body_force, P, f_u, solve, system, tol_picard, max_picard)
    elif wall_speed is None:
        full, residual, method = solve(1.0, 1.0)   # unit problem, scaled below
        scale_u, scale_p = body_force / viscosity, body_force
    else:
        full, residual, method = solve(viscosity, body_force)
    solve_s = time.perf_counter() - t1
    u = full[:basis_u.N] * scale_u
    p = full[basis_u.N:] * scale_p
    p -= p.mean()
    # x-reaction of the walls: the residual of the x-momentum rows at the wall DOFs. Summed,
    # it equals minus the body force on the fluid (discrete force balance).
    wall_red = np.unique(red_u[wall_dofs])
    x_rows = np.zeros(n_red, bool)
    x_rows[np.unique(red_u[comp == 0])] = True
    sel = wall_red[x_rows[wall_red]]
    reaction_x = float(residual[sel].sum()) * scale_p
    return StokesSolution(mesh, basis_u, basis_p, u, p, viscosity, body_force, lx, ly,
                          dofs=int(free.size),
                          timings={"assembly_s": assembly_s, "solve_s": solve_s,
                                   "solver": method},
                          iterations=iterations, reaction_x=reaction_x,
                          scalable=not navier_stokes and wall_speed is None)


def peak_speed(sol):
    """max |u| [m/s] over the velocity DOFs (P2: vertices and edge midpoints)."""
    ux, uy = (sol.u[idx] for idx in sol.basis_u.split_indices())
    return float(np.hypot(ux, uy).max())


def superficial_velocity(sol):
    """U = (1 / cell area) int_fluid u_x dA [m/s]: the Darcy (superficial) velocity."""
    flux = asm(_velocity_x, sol.basis_u, u=sol.basis_u.interpolate(sol.u))
    return float(flux) / (sol.lx * sol.ly)


def fluid_area(sol):
    @Functional
    def one(w):
        return 1.0 + 0.0 * w.x[0]
    return float(asm(one, sol.basis_p))


def _locate(mesh, points):
    """Element index of each point (2, n), or -1 outside the mesh.

    scikit-fem has no point location on curved (quadratic) meshes, so points are located on
    the straight-sided triangles of the vertices. A point in the thin sliver between a
    straight edge and its curved solid boundary is assigned to the nearest element by
    centroid, which is the curved boundary element it lies in.
    """
    from skfem import MeshTri1

    linear = MeshTri1(mesh.p, mesh.t)
    v = linear.p[:, linear.t]                       # (2, 3, ne)
    x, y = points
    cells = np.full(points.shape[1], -1, dtype=np.int64)
    try:
        found = linear.element_finder()(x, y)
        cells[:] = found
    except ValueError:
        for k in range(points.shape[1]):
            try:
                cells[k] = linear.element_finder()(x[k:k + 1], y[k:k + 1])[0]
            except ValueError:
                centroid = v.mean(axis=1)
                cells[k] = int(np.argmin(np.hypot(centroid[0] - x[k], centroid[1] - y[k])))
    return cells


def probe_matrix(basis, points):
    """Sparse matrix evaluating a scalar field of ``basis`` at points (2, n) [m]."""
    cells = _locate(basis.mesh, points)
    local = basis.mapping.invF(points[:, :, None], tind=cells)
    phis = np.array([basis.elem.gbasis(basis.mapping, local, k, tind=cells)[0]
                     for k in range(basis.Nbfun)]).reshape(basis.Nbfun, -1)
    rows = np.tile(np.arange(points.shape[1]), basis.Nbfun)
    cols = basis.element_dofs[:, cells].ravel()
    return sp.coo_matrix((phis.ravel(), (rows, cols)),
                         shape=(points.shape[1], basis.N)).tocsr()


def velocity_on_points(sol, points, solid_mask=None):
    """u_x [m/s] at points (2, n) [m]; points inside solids (solid_mask True) get 0."""
    points = np.asarray(points, dtype=float)
    out = np.zeros(points.shape[1])
    inside = np.ones(points.shape[1], bool) if solid_mask is None else ~solid_mask
    if inside.any():
        (ux, bx), _ = sol.basis_u.split(sol.u)
        out[inside] = probe_matrix(bx, points[:, inside]) @ ux
    return out


def write_vtu(sol, path):
    """Write the velocity [m/s] and pressure [m^2/s^2] at the mesh nodes as VTU (meshio), for
    ParaView. On a quadratic mesh the nodes are the P2 DOF locations: vertex DOFs first, then
    edge DOFs, in the order of the mesh's own nodes; the P1 pressure is interpolated to edge
    midpoints as the mean of the two vertices."""
    (ux, bx), (uy, _) = sol.basis_u.split(sol.u)
    nodes = np.concatenate([bx.nodal_dofs[0], bx.facet_dofs[0]]) if bx.facet_dofs.size \
        else bx.nodal_dofs[0]
    velocity = np.column_stack([ux[nodes], uy[nodes], np.zeros(nodes.size)])
    p_vertex = sol.p[sol.basis_p.nodal_dofs[0]]
    pressure = p_vertex
    if nodes.size > p_vertex.size:
        pressure = np.concatenate([p_vertex, p_vertex[sol.mesh.facets].mean(axis=0)])
    sol.mesh.save(str(path), point_data={"velocity": velocity, "pressure": pressure})
