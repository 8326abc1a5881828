"""Time stepping: velocity Verlet with a predicted velocity, guard checks, Verlet-list upkeep.

Scheme (one force evaluation per step, second order):
    x^{n+1}  = x^n + dt (v^n + dt/2 a^n + drift^n)     (drift: XSPH, transport velocity)
    v*       = v^n + dt a^n,      rho* = rho^n + dt drho^n          (predictor)
    a^{n+1}, drho^{n+1} = rates(x^{n+1}, v*, rho*)
    v^{n+1}  = v^n + dt/2 (a^n + a^{n+1}),  rho^{n+1} = rho^n + dt/2 (drho^n + drho^{n+1})
The forces depend on velocity (viscosity) and density (pressure), so plain velocity Verlet
would evaluate them at a lagged state and drop to first order; the predicted state differs
from the corrected one by O(dt^2), which keeps the trapezoidal update second order while
costing a single pair pass per step (Groot & Warren 1997's modified Verlet with lambda = 1).
A steady state is a fixed point (a = 0, drho = 0), so it does not depend on dt; the
transport velocity's drift coefficient is (dt_a / 2) p_b with dt_a the acoustic limit, not
dt (simulation.scheme_terms). With implicit viscosity (sphcore.viscosity) the step ends with
the viscous correction, which makes the viscous part Crank-Nicolson.

``advance`` runs a chunk of steps entirely in Numba and returns a :class:`Chunk` with a
status code; the Python driver (``sphcore.simulation``) turns a non-zero code into an
exception.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .boundaries import fluid_surface_distances, solid_boundary_values
from .jitcache import compiled_only
from .neighbours import bin_particles, build_verlet_list, pair_distance_change_bound
from .rates import equation_of_state, fluid_rates, summation_density
from .terms import store_pressure_terms
from .viscosity import implicit_viscous_correction, store_right_side

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_DENSITY = 2
STATUS_LEFT_DOMAIN = 3
STATUS_MACH = 4
STATUS_NEIGHBOUR_OVERFLOW = 5
STATUS_IN_SOLID = 6


class Chunk(NamedTuple):
    """What :func:`advance` reports of a chunk of steps."""

    status: int                      # STATUS_*
    steps: int                       # steps done
    max_density_deviation: float     # largest |rho/rho0 - 1| seen at the guard checks
    rebuilds: int                    # Verlet-list rebuilds
    culprit: int                     # particle that fired the guard, -1 if none
    mean_u: float                    # chunk average of the mean u_x [m/s]; 0 without steps


@compiled_only(parallel=True)
def _drift_predict(particles, n, dt, eos, domain, continuity_density):
    """Drift positions, predict velocity (and, with the continuity density, density and
    pressure; summation density is computed from the new positions instead)."""
    pos, vel, rho = particles.position, particles.velocity, particles.density
    acc, drift, vel_pred = particles.acceleration, particles.drift, particles.velocity_predicted
    rho_pred, drho, prs = (particles.density_predicted, particles.density_rate,
                           particles.pressure_terms)
    acc_old, drho_old = particles.acceleration_old, particles.density_rate_old
    half_dt2 = 0.5 * dt * dt
    for i in prange(n):
        x = pos[i, 0] + dt * (vel[i, 0] + drift[i, 0]) + half_dt2 * acc[i, 0]
        y = pos[i, 1] + dt * (vel[i, 1] + drift[i, 1]) + half_dt2 * acc[i, 1]
        if domain.periodic_x:
            x -= domain.lx * math.floor(x / domain.lx)
        if domain.periodic_y:
            y -= domain.ly * math.floor(y / domain.ly)
        pos[i, 0] = x
        pos[i, 1] = y
        vel_pred[i, 0] = vel[i, 0] + dt * acc[i, 0]
        vel_pred[i, 1] = vel[i, 1] + dt * acc[i, 1]
        if continuity_density:
            rho_pred[i] = rho[i] + dt * drho[i]
            store_pressure_terms(prs, i, rho_pred[i], eos)
        acc_old[i, 0] = acc[i, 0]
        acc_old[i, 1] = acc[i, 1]
        drho_old[i] = drho[i]


@compiled_only(parallel=True)
def _correct(particles, n, dt, continuity_density, implicit):
    """Trapezoidal update of velocity and (continuity) density; with summation density the
    density is the one of the new positions. With implicit viscosity (``implicit``
    active) also the right side of its solve (:func:`sphcore.viscosity.store_right_side`):
    a serial pass after this loop would re-read the rows the other threads have just
    written, at the cost of a sweep (D65). Returns the sum of u_x [m/s]."""
    vel, rho, acc, acc_old = (particles.velocity, particles.density, particles.acceleration,
                              particles.acceleration_old)
    pred, rhs, first_iterate = (particles.velocity_predicted, implicit.right_side,
                                implicit.correction)
    implicit_active = implicit.active
    half_dt = 0.5 * dt
    total_u = 0.0
    for i in prange(n):
        vel[i, 0] += half_dt * (acc_old[i, 0] + acc[i, 0])
        vel[i, 1] += half_dt * (acc_old[i, 1] + acc[i, 1])
        if continuity_density:
            rho[i] += half_dt * (particles.density_rate_old[i] + particles.density_rate[i])
        else:
            rho[i] = particles.density_predicted[i]
        if implicit_active:
            store_right_side(vel, pred, rhs, first_iterate, i)
        total_u += vel[i, 0]
    return total_u


@compiled_only()
def guard_check(particles, n, rest_density, guard, domain):
    """Return (status, largest |rho/rho0 - 1|, offending particle) for the first n particles.

    guard.solid_raster[j, i] is True where the raster cell of side guard.raster_spacing [m]
    lies wholly inside a solid; a fluid particle in such a cell has entered the skeleton.
    """
    pos, vel, rho = particles.position, particles.velocity, particles.density
    raster, spacing = guard.solid_raster, guard.raster_spacing
    ny_r, nx_r = raster.shape
    largest = 0.0
    # where several criteria fire at one check, the most specific diagnosis wins:
    # non-finite > position (wall crossed, inside a solid) > density > speed
    rank = 0
    status = STATUS_OK
    culprit = -1
    for i in range(n):
        if not (math.isfinite(vel[i, 0]) and math.isfinite(vel[i, 1])
                and math.isfinite(rho[i]) and math.isfinite(pos[i, 0])
                and math.isfinite(pos[i, 1])):
            return STATUS_NONFINITE, math.inf, i
        dev = abs(rho[i] / rest_density - 1.0)
        largest = max(largest, dev)
        if rank < 3:
            if (domain.wall_bottom and pos[i, 1] <= 0.0) or (domain.wall_top
                                                            and pos[i, 1] >= domain.ly):
                status, culprit, rank = STATUS_LEFT_DOMAIN, i, 3
            elif raster[int(pos[i, 1] / spacing) % ny_r, int(pos[i, 0] / spacing) % nx_r]:
                status, culprit, rank = STATUS_IN_SOLID, i, 3
            elif rank < 2 and dev > guard.max_density_deviation:
                status, culprit, rank = STATUS_DENSITY, i, 2
            elif rank < 1 and (vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1]
                               > guard.max_speed * guard.max_speed):
                status, culprit, rank = STATUS_MACH, i, 1
    return status, largest, culprit


@compiled_only()
def lattice_order(position, n, domain, spacing):
    """Permutation that puts the first n particles in x-major order of the lattice cells of
    side ``spacing`` [m] they sit in (cells shifted by dx / 4 so that points on or half-way
    between grid lines bin robustly). A counting sort, stable, O(n + cells)."""
    nx = max(1, int(round(domain.lx / spacing)))
    ny = max(1, int(round(domain.ly / spacing)))
    start = np.zeros(nx * ny + 1, np.int64)
    key = np.empty(n, np.int64)
    for i in range(n):
        cx = int(math.floor(position[i, 0] / spacing + 0.25)) % nx
        cy = int(math.floor(position[i, 1] / spacing + 0.25)) % ny
        key[i] = cx * ny + cy
        start[key[i] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    perm = np.empty(n, np.int64)
    for i in range(n):
        perm[start[key[i]]] = i
        start[key[i]] += 1
    return perm


@compiled_only()
def sort_by_lattice_cell(particles, n, domain, spacing):
    """Permute the first n (fluid) particles of every array of ``particles`` into the
    initial lattice's order (:func:`lattice_order`). Shear flow scrambles that order
    within a few hundred steps, and the pair loops then read their partners from all over
    memory; this puts them back to neighbours-in-memory order. Solid particles never move
    and keep their order. Particle identity is not kept: every per-particle array is
    permuted alike, so outputs stay consistent; the lists must be rebuilt after it."""
    perm = lattice_order(particles.position, n, domain, spacing)
    for a in (particles.position, particles.velocity, particles.acceleration,
              particles.drift, particles.velocity_predicted, particles.acceleration_old,
              particles.position_at_build, particles.pressure_terms):
        _permute_rows(a, perm)
    for a in (particles.density, particles.density_rate, particles.density_predicted,
              particles.density_rate_old):
        _permute_scalars(a, perm)


@compiled_only()
def _permute_rows(table, perm):
    """table[:n] = table[perm] row by row, n = len(perm) (loops: see copy_vectors)."""
    moved = np.empty((perm.shape[0], table.shape[1]))
    for i in range(perm.shape[0]):
        for c in range(table.shape[1]):
            moved[i, c] = table[perm[i], c]
    for i in range(perm.shape[0]):
        for c in range(table.shape[1]):
            table[i, c] = moved[i, c]


@compiled_only()
def _permute_scalars(values, perm):
    """values[:n] = values[perm], n = len(perm)."""
    moved = np.empty(perm.shape[0])
    for i in range(perm.shape[0]):
        moved[i] = values[perm[i]]
    for i in range(perm.shape[0]):
        values[i] = moved[i]


@njit(cache=True, inline="always")
def list_capacity(lists):
    """Neighbours a row of the Verlet lists holds (the pair and the side lists alike): a
    build that returns more has overflowed, and the pair loops must not run on it."""
    return min(lists.pairs.shape[1], lists.side.shape[1])


@compiled_only()
def copy_vectors(source, target):
    """target[i] = source[i] for (N, 2) arrays (a loop: a slice assignment would compile
    Numba's shape-error formatting, seconds of JIT for nothing)."""
    for i in range(source.shape[0]):
        target[i, 0] = source[i, 0]
        target[i, 1] = source[i, 1]


@compiled_only()
def copy_scalars(source, target):
    """target[i] = source[i] for (N,) arrays (see :func:`copy_vectors`)."""
    for i in range(source.shape[0]):
        target[i] = source[i]


@compiled_only()
def rebuild_neighbours(particles, n_fluid, domain, lists):
    """Rebuild the Verlet lists of all particles (the first n_fluid fluid, the rest solid)
    from a fresh cell list; return the largest list length."""
    pos = particles.position
    bin_particles(pos, domain, lists)
    largest = build_verlet_list(pos, n_fluid, domain, lists)
    copy_vectors(pos, particles.position_at_build)
    return largest


@compiled_only()
def _solid_values(particles, n, fluid, eos, domain, lists, solid_particles, surface):
    """Boundary values of the solid particles; compiled out of a scene without any."""
    if solid_particles is not None:
        fluid_surface_distances(particles.position, lists.side_count, surface)
        solid_boundary_values(particles, n, fluid, eos, domain, lists, surface)


@compiled_only()
def _implicit_viscosity(total_u, particles, n, fluid, domain, lists, terms):
    """The implicit viscous correction of the step's velocity (sphcore.viscosity), and the
    new sum of u_x [m/s]; total_u when the run takes the explicit step (not active)."""
    implicit = terms.implicit_viscosity
    if not implicit.active:
        return total_u
    return implicit_viscous_correction(particles, n, fluid, domain, lists, implicit,
                                       terms.solid_particles, terms.surface_no_slip)


@compiled_only()
def evaluate_rates(particles, n, fluid, eos, domain, lists, terms):
    """The rates of the n fluid particles at the predicted state, after the summation
    density (if the scheme uses it) and the solid particles' boundary values."""
    if terms.continuity is None:
        # density from the new positions replaces the predicted one (and its pressure)
        summation_density(particles, fluid, eos, domain, lists, terms.mirror_walls)
    _solid_values(particles, n, fluid, eos, domain, lists, terms.solid_particles,
                  terms.surface_no_slip)
    fluid_rates(particles, fluid, domain, lists, terms.continuity, terms.artificial_stress,
                terms.xsph, terms.wall_repulsion, terms.transport_velocity, terms.mirror_walls,
                terms.implicit_viscosity)


@njit(cache=True, inline="always")
def _begin(particles, n, fluid, eos, domain, lists, terms, max_nbr):
    """The run's start: the Verlet lists built, then the rates of the n fluid particles and
    the boundary values of the solid particles n.. taken at the initial state. Returns False
    (and takes no rates) if a list holds more than max_nbr neighbours."""
    if rebuild_neighbours(particles, n, domain, lists) > max_nbr:
        return False
    copy_vectors(particles.velocity, particles.velocity_predicted)
    copy_scalars(particles.density, particles.density_predicted)
    if terms.continuity is not None:
        equation_of_state(particles.density_predicted, particles.pressure_terms, n, eos)
    evaluate_rates(particles, n, fluid, eos, domain, lists, terms)
    # with summation density the initial density is the one of the initial positions
    copy_vectors(particles.velocity_predicted, particles.velocity)
    copy_scalars(particles.density_predicted, particles.density)
    return True


@njit(cache=True)
def advance(n_steps, dt, particles, n, fluid, eos, domain, lists, terms, guard, upkeep,
            start):
    """Advance the n fluid particles ``n_steps`` steps of size dt [s]; the particles from n
    on are fixed solid particles whose boundary values are renewed every step. Returns a
    :class:`Chunk`; its mean_u is the time average of the mean u_x over the chunk, which
    filters the acoustic oscillations of the weakly compressible fluid out of the
    steady-state test.

    Guard checks run every ``guard.check_every`` steps and after the last step, so a
    divergence is caught within check_every steps of its first sign. The lists are rebuilt
    once a pair's distance may have changed by ``upkeep.skin`` [m]
    (:func:`sphcore.neighbours.pair_distance_change_bound`); ``upkeep.sort_spacing`` > 0
    [m]: the fluid particles are put back in lattice order (:func:`sort_by_lattice_cell`)
    at each rebuild. start: the run's first call, which builds the lists and takes the
    rates at the initial state before its steps (:func:`_begin`; n_steps may be 0). One
    entry point does both: each separately compiled function re-optimises all the code it
    calls, and a Python entry adds the unboxing of every array (docs/decisions.md, D64).
    """
    continuity_density = terms.continuity is not None
    max_nbr = list_capacity(lists)
    if start and not _begin(particles, n, fluid, eos, domain, lists, terms, max_nbr):
        return Chunk(STATUS_NEIGHBOUR_OVERFLOW, 0, 0.0, 0, -1, 0.0)
    largest_dev = 0.0
    rebuilds = 0
    sum_mean_u = 0.0
    for step in range(n_steps):
        _drift_predict(particles, n, dt, eos, domain, continuity_density)
        if pair_distance_change_bound(particles, n, domain,
                                      terms.solid_particles is not None) > upkeep.skin:
            rebuilds += 1
            if upkeep.sort_spacing > 0.0:
                sort_by_lattice_cell(particles, n, domain, upkeep.sort_spacing)
            if rebuild_neighbours(particles, n, domain, lists) > max_nbr:
                return Chunk(STATUS_NEIGHBOUR_OVERFLOW, step + 1, largest_dev, rebuilds, -1, 0.0)
        evaluate_rates(particles, n, fluid, eos, domain, lists, terms)
        total_u = _implicit_viscosity(_correct(particles, n, dt, continuity_density,
                                               terms.implicit_viscosity),
                                      particles, n, fluid, domain, lists, terms)
        sum_mean_u += total_u / n
        if (step + 1) % guard.check_every == 0 or step == n_steps - 1:
            status, dev, culprit = guard_check(particles, n, eos.rest_density, guard, domain)
            largest_dev = max(largest_dev, dev)
            if status != STATUS_OK:
                return Chunk(status, step + 1, largest_dev, rebuilds, culprit, 0.0)
    return Chunk(STATUS_OK, n_steps, largest_dev, rebuilds, -1,
                 sum_mean_u / n_steps if n_steps > 0 else 0.0)
