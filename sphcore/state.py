"""Named containers of the solver's state and parameters, as Numba reads them.

Every container is a flat ``typing.NamedTuple``: Numba 0.68 passes flat NamedTuples (of
arrays, scalars, or None for a term that is off) into ``parallel=True`` functions, but not
NamedTuples nested inside others. So the parallel passes take each container as its own
argument, and only the serial time stepper takes :class:`Terms`, whose fields are the
parameter containers of the optional terms, and hands each one on.

Inside a ``prange`` loop (and the inline functions it calls) an array is written only
through a local bound before the loop: Numba 0.68 drops the writes to an array read off a
NamedTuple inside the loop body (``lists.pair_count[i] = c`` writes nothing), while reads
that way are fine.

A term that is off is None, and Numba compiles one version of each pass per combination of
the terms that are on, with the others removed (it prunes ``x is None`` branches on
arguments), so a term that is off costs nothing.

SI units throughout: m, s, kg, Pa, N/kg (= m/s^2).
"""

from typing import NamedTuple

import numpy as np
from numba import config

# per particle: P, P/rho^2, R, 1/rho, 1/rho^2 (see terms.pressure_terms)
PRESSURE_COLUMNS = 5
# per particle, the sums a pair loop scatters to the other particle of each fluid pair:
# acceleration x, y, density rate, drift x, y (see rates.fluid_rates)
SCATTER_COLUMNS = 5
# fluid particles per task of a parallel pair loop: a call from a parallel loop costs about
# a pair loop of one particle, and a task of this many shares one call (docs/decisions.md, D65)
TASK_PARTICLES = 32


class Particles(NamedTuple):
    """Per-particle arrays: fluid particles first (n_fluid), then fixed solid particles,
    whose velocity, density and pressure hold their boundary values."""

    position: np.ndarray             # (N, 2) [m]
    velocity: np.ndarray             # (N, 2) [m/s]
    density: np.ndarray              # (N,) [kg/m^3]
    acceleration: np.ndarray         # (N, 2) [m/s^2] of the last rate evaluation
    density_rate: np.ndarray         # (N,) [kg/(m^3 s)], continuity density
    drift: np.ndarray                # (N, 2) [m/s]: XSPH and transport velocity, added to dx/dt
    velocity_predicted: np.ndarray   # (N, 2) [m/s] predictor state the rates are taken at
    density_predicted: np.ndarray    # (N,) [kg/m^3]
    acceleration_old: np.ndarray     # (N, 2) [m/s^2] of the previous step (trapezoid)
    density_rate_old: np.ndarray     # (N,) [kg/(m^3 s)]
    pressure_terms: np.ndarray       # (N, PRESSURE_COLUMNS), see terms.pressure_terms
    position_at_build: np.ndarray    # (N, 2) [m] positions at the last list build


class Domain(NamedTuple):
    """The rectangle [0, lx) x [0, ly) [m], its periodic directions and its walls."""

    lx: float
    ly: float
    periodic_x: bool
    periodic_y: bool
    wall_bottom: bool                # a wall at y = 0
    wall_top: bool                   # a wall at y = ly


class Fluid(NamedTuple):
    """What every pair term reads: particle mass, smoothing length, viscosity, forcing."""

    mass: float                      # [kg] per particle (rho0 dx^2 per unit depth)
    smoothing_length: float          # h [m]
    viscosity: float                 # nu [m^2/s]
    viscosity_softening: float       # eta^2 [m^2] of the Morris viscous term
    body_force_x: float              # b [N/kg]
    body_force_y: float


class EquationOfState(NamedTuple):
    """Tait equation of state and the per-particle pressure terms (terms.pressure_terms)."""

    rest_density: float              # rho0 [kg/m^3]
    reference_pressure: float        # P0 [Pa]
    gamma: float
    stress_eps1: float               # eps1 of the artificial stress, 0 when it is off
    background_pressure: float       # [Pa], added to every pressure


class ArtificialStress(NamedTuple):
    """Monaghan (2000) / Gray et al. (2001) artificial stress R_ij f_ij^n."""

    eps2: float                      # coefficient where both pressures are positive
    exponent: int                    # n; an integer makes f^n a few multiplications
    inverse_reference_weight: float  # 1 / W(dx) [m^2]


class WallRepulsion(NamedTuple):
    """Lennard-Jones repulsion from walls and solid particles (boundaries.lennard_jones)."""

    strength: float                  # D [m^2/s^2]
    cutoff: float                    # r0 [m]
    p1: float
    p2: float


class MirrorWalls(NamedTuple):
    """Wall speeds in x [m/s]; the side lists hold mirror images with ghost velocities."""

    u_bottom: float
    u_top: float


class SurfaceNoSlip(NamedTuple):
    """The no-slip extrapolated to the true solid surface (boundaries.solid_boundary_values)."""

    distance: np.ndarray             # (ny, nx) signed distance [m] to the surface, < 0 inside
    spacing: float                   # [m] of that raster
    max_ratio: float                 # cap of the linear extrapolation ratio d_w / d_f
    min_distance: float              # [m] fluid distances below it count as it
    min_spread: float                # [m] least spread of those distances for the quadratic fit
    solid_depth: np.ndarray          # (n_solid,) depth [m] of each solid particle, >= 0
    fluid_distance: np.ndarray       # (n_fluid,) [m] of this step, at fluid next to solid


class Terms(NamedTuple):
    """The optional terms of the scheme: each one's parameters, or None when it is off."""

    continuity: object               # True: continuity density; None: summation density
    artificial_stress: object        # ArtificialStress or None
    xsph: object                     # XSPH coefficient eps, or None
    wall_repulsion: object           # WallRepulsion or None
    transport_velocity: object       # p_b dt_a / 2 [Pa s] of the transport velocity (dt_a the
                                     # acoustic time-step limit), or None
    mirror_walls: object             # MirrorWalls, or None in a scene without walls
    solid_particles: object          # True in a scene with solid particles, else None
    surface_no_slip: object          # SurfaceNoSlip, or None (Adami's no-slip, or no solid)
    implicit_viscosity: object       # viscosity.ImplicitViscosity (active or not)


class NeighbourLists(NamedTuple):
    """Cell list and Verlet lists (neighbours.build_verlet_list), and the pair loops'
    per-thread buffers."""

    radius: float                    # r_list = 3h + skin [m]
    cells_x: int
    cells_y: int
    cell_start: np.ndarray           # (cells + 1,) int64
    cell_particles: np.ndarray       # (N,) int64
    cell_of: np.ndarray              # (N,) int64 scratch
    pairs: np.ndarray                # (N, width) int32: fluid partners j > i; solid: fluid
    pair_count: np.ndarray           # (N,) int32
    side: np.ndarray                 # (n_fluid, width) int32: solid and mirror neighbours
    side_image: np.ndarray           # (n_fluid, width) int8 image codes (neighbours.IMAGE_*)
    side_count: np.ndarray           # (n_fluid,) int32
    scatter: np.ndarray              # (threads, n_fluid, SCATTER_COLUMNS), see allocate_lists
    pair_weights: np.ndarray         # (threads, width), see summation_density


class ListUpkeep(NamedTuple):
    """When the time stepper rebuilds the Verlet lists (integrator.advance)."""

    skin: float                      # [m] rebuild once a pair's distance may have changed by it
    sort_spacing: float              # [m] lattice spacing of the sort at a rebuild; 0: no sort


class Guard(NamedTuple):
    """Divergence guard of the time stepper (integrator.guard_check)."""

    check_every: int                 # steps between checks
    max_density_deviation: float     # |rho / rho0 - 1| allowed
    max_speed: float                 # [m/s] max_mach x sound speed
    solid_raster: np.ndarray         # (ny, nx) bool: cell wholly inside a solid
    raster_spacing: float            # [m]


def allocate_particles(position, velocity, density):
    """:class:`Particles` with copies of the given arrays and zeroed rates."""
    n = position.shape[0]
    position = np.ascontiguousarray(position, dtype=np.float64).copy()
    return Particles(
        position=position,
        velocity=np.ascontiguousarray(velocity, dtype=np.float64).copy(),
        density=np.ascontiguousarray(density, dtype=np.float64).copy(),
        acceleration=np.zeros((n, 2)), density_rate=np.zeros(n), drift=np.zeros((n, 2)),
        velocity_predicted=np.zeros((n, 2)), density_predicted=np.zeros(n),
        acceleration_old=np.zeros((n, 2)), density_rate_old=np.zeros(n),
        pressure_terms=np.zeros((n, PRESSURE_COLUMNS)), position_at_build=position.copy())


def allocate_lists(radius, cells_x, cells_y, n_fluid, n_total, width):
    """Zeroed :class:`NeighbourLists` for n_total particles (n_fluid of them fluid), rows of
    ``width`` neighbours. The scatter buffer has a slice per Numba thread: each thread adds
    the partner's share of its pairs to its own slice, so the pair loops need no atomics,
    and the pass after each pair loop reduces over threads and zeroes them again."""
    threads = config.NUMBA_NUM_THREADS
    return NeighbourLists(
        radius=float(radius), cells_x=int(cells_x), cells_y=int(cells_y),
        cell_start=np.zeros(cells_x * cells_y + 1, np.int64),
        cell_particles=np.zeros(n_total, np.int64), cell_of=np.zeros(n_total, np.int64),
        pairs=np.zeros((n_total, width), np.int32), pair_count=np.zeros(n_total, np.int32),
        side=np.zeros((n_fluid, width), np.int32), side_image=np.zeros((n_fluid, width), np.int8),
        side_count=np.zeros(n_fluid, np.int32),
        scatter=np.zeros((threads, n_fluid, SCATTER_COLUMNS)),
        pair_weights=np.zeros((threads, width)))
