"""Time stepping: velocity Verlet with a predicted velocity, guard checks, Verlet-list upkeep.

Scheme (one force evaluation per step, second order):
    x^{n+1}  = x^n + dt (v^n + dt/2 a^n + xsph^n)
    v*       = v^n + dt a^n,      rho* = rho^n + dt drho^n          (predictor)
    a^{n+1}, drho^{n+1} = rates(x^{n+1}, v*, rho*)
    v^{n+1}  = v^n + dt/2 (a^n + a^{n+1}),  rho^{n+1} = rho^n + dt/2 (drho^n + drho^{n+1})
The forces depend on velocity (viscosity) and density (pressure), so plain velocity Verlet
would evaluate them at a lagged state and drop to first order; the predicted state differs
from the corrected one by O(dt^2), which keeps the trapezoidal update second order while
costing a single pair pass per step (Groot & Warren 1997's modified Verlet with lambda = 1).
A steady state is a fixed point (a = 0, drho = 0), so it does not depend on dt, except
through the transport velocity, whose drift coefficient is (dt / 2) p_b (physics.py): in
the cylinder cell at 32 across k moves by 0.5-0.8% per doubling of dt (stability study).

``advance`` runs a chunk of steps entirely in Numba and returns a status code; the Python
driver (``sphcore.simulation``) turns a non-zero code into an exception.
"""

import math

import numpy as np
from numba import njit, prange

from .neighbours import bin_particles, build_verlet_list, max_displacement
from .physics import (PRS_COLUMNS, equation_of_state, fluid_rates, fluid_surface_distances,
                      pressure_terms, solid_boundary_values, summation_density)

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_DENSITY = 2
STATUS_LEFT_DOMAIN = 3
STATUS_MACH = 4
STATUS_NEIGHBOUR_OVERFLOW = 5
STATUS_IN_SOLID = 6


@njit(cache=True, parallel=True)
def _drift_predict(pos, vel, rho, acc, drho, xsph, vel_pred, rho_pred, acc_old, drho_old,
                   prs, n, dt, rest_density, p0, gamma, eps1, p_background, lx, ly, periodic_x,
                   periodic_y, use_summation):
    """Drift positions, predict velocity (and, with the continuity density, density and
    pressure; summation density is computed from the new positions instead)."""
    half_dt2 = 0.5 * dt * dt
    for i in prange(n):
        x = pos[i, 0] + dt * (vel[i, 0] + xsph[i, 0]) + half_dt2 * acc[i, 0]
        y = pos[i, 1] + dt * (vel[i, 1] + xsph[i, 1]) + half_dt2 * acc[i, 1]
        if periodic_x:
            x -= lx * math.floor(x / lx)
        if periodic_y:
            y -= ly * math.floor(y / ly)
        pos[i, 0] = x
        pos[i, 1] = y
        vel_pred[i, 0] = vel[i, 0] + dt * acc[i, 0]
        vel_pred[i, 1] = vel[i, 1] + dt * acc[i, 1]
        if not use_summation:
            rho_pred[i] = rho[i] + dt * drho[i]
            (prs[i, 0], prs[i, 1], prs[i, 2], prs[i, 3],
             prs[i, 4]) = pressure_terms(rho_pred[i], rest_density, p0, gamma, eps1,
                                         p_background)
        acc_old[i, 0] = acc[i, 0]
        acc_old[i, 1] = acc[i, 1]
        drho_old[i] = drho[i]


@njit(cache=True, parallel=True)
def _correct(vel, rho, rho_pred, acc, drho, acc_old, drho_old, n, dt, use_summation):
    """Trapezoidal update of velocity and (continuity) density; with summation density the
    density is the one of the new positions. Returns the sum of u_x [m/s]."""
    half_dt = 0.5 * dt
    total_u = 0.0
    for i in prange(n):
        vel[i, 0] += half_dt * (acc_old[i, 0] + acc[i, 0])
        vel[i, 1] += half_dt * (acc_old[i, 1] + acc[i, 1])
        if use_summation:
            rho[i] = rho_pred[i]
        else:
            rho[i] += half_dt * (drho_old[i] + drho[i])
        total_u += vel[i, 0]
    return total_u


@njit(cache=True)
def guard_check(pos, vel, rho, n, rest_density, max_density_deviation, max_speed,
                ly, wall_bottom, wall_top, solid_raster, raster_spacing):
    """Return (status, largest |rho/rho0 - 1|, offending particle) for the first n particles.

    solid_raster[j, i] is True where the raster cell of side raster_spacing [m] lies wholly
    inside a solid; a fluid particle in such a cell has entered the skeleton.
    """
    ny_r, nx_r = solid_raster.shape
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
            if (wall_bottom and pos[i, 1] <= 0.0) or (wall_top and pos[i, 1] >= ly):
                status, culprit, rank = STATUS_LEFT_DOMAIN, i, 3
            elif solid_raster[int(pos[i, 1] / raster_spacing) % ny_r,
                              int(pos[i, 0] / raster_spacing) % nx_r]:
                status, culprit, rank = STATUS_IN_SOLID, i, 3
            elif rank < 2 and dev > max_density_deviation:
                status, culprit, rank = STATUS_DENSITY, i, 2
            elif rank < 1 and (vel[i, 0] * vel[i, 0] + vel[i, 1] * vel[i, 1]
                               > max_speed * max_speed):
                status, culprit, rank = STATUS_MACH, i, 1
    return status, largest, culprit


@njit(cache=True)
def sort_by_lattice_cell(state, n, lx, ly, spacing):
    """Permute the first n (fluid) particles of every per-particle array of ``state`` into
    x-major order of the lattice cells of side ``spacing`` [m] (dx) they sit in: the order
    the initial lattice has (each lattice point alone in its cell, cells shifted by dx / 4 so
    that points on or half-way between grid lines bin robustly). Shear flow scrambles the
    initial order within a few hundred steps, and the pair loops then read their partners
    from all over memory; this puts them back to the lattice's neighbours-in-memory order.
    (Sorting by the coarser cells of the neighbour search, 3.5 dx wide, gained nothing: the
    cylinder cell at 128 across ran to t = 0.25 s at 203 steps/s, 207 unsorted.)
    A counting sort, stable, O(n + cells). Solid particles (index n on) never move and
    keep their order. Particle identity is not kept: every per-particle array is permuted
    alike, so outputs stay consistent; the lists must be rebuilt after it."""
    pos = state[0]
    nx = max(1, int(round(lx / spacing)))
    ny = max(1, int(round(ly / spacing)))
    start = np.zeros(nx * ny + 1, np.int64)
    key = np.empty(n, np.int64)
    for i in range(n):
        cx = int(math.floor(pos[i, 0] / spacing + 0.25)) % nx
        cy = int(math.floor(pos[i, 1] / spacing + 0.25)) % ny
        key[i] = cx * ny + cy
        start[key[i] + 1] += 1
    for c in range(nx * ny):
        start[c + 1] += start[c]
    perm = np.empty(n, np.int64)
    for i in range(n):
        perm[start[key[i]]] = i
        start[key[i]] += 1
    for a in (state[0], state[1], state[3], state[5], state[6], state[8], state[11]):
        a[:n] = a[perm]
    for a in (state[2], state[4], state[7], state[9]):
        a[:n] = a[perm]
    state[10][:n] = state[10][perm]


@njit(cache=True)
def list_capacity(grid):
    """Neighbours a row of the Verlet lists holds (the pair and the side lists alike): a
    build that returns more has overflowed, and the pair loops must not run on it."""
    return min(grid[6].shape[1], grid[8].shape[1])


@njit(cache=True)
def rebuild_neighbours(pos, pos_at_build, n_fluid, n, geometry, grid):
    """Rebuild the Verlet lists of all n particles (the first n_fluid fluid, the rest solid)
    from a fresh cell list; return the largest list length."""
    (lx, ly, periodic_x, periodic_y, wall_bottom, wall_top, u_wall_bottom, u_wall_top) = geometry
    (r_list, ncx, ncy, cell_start, cell_particles, cell_of, nbr, nbr_count, side, side_image,
     side_count, scratch) = grid[:12]
    bin_particles(pos, lx, ly, ncx, ncy, cell_start, cell_particles, cell_of)
    largest = build_verlet_list(pos, n_fluid, n, lx, ly, periodic_x, periodic_y, wall_bottom,
                                wall_top, r_list, ncx, ncy, cell_start, cell_particles,
                                nbr, nbr_count, side, side_image, side_count)
    for i in range(n):
        pos_at_build[i, 0] = pos[i, 0]
        pos_at_build[i, 1] = pos[i, 1]
    return largest


@njit(cache=True)
def compute_rates(state, n, n_total, physics, geometry, grid):
    """Rates of the n fluid particles at the current (pos, vel, rho) of ``state``, after the
    boundary values of the solid particles n..n_total-1; used once at start-up."""
    (pos, vel, rho, acc, drho, xsph, vel_pred, rho_pred, acc_old, drho_old, prs,
     pos_at_build) = state
    (mass, h, nu, eta2, body_x, body_y, rest_density, p0, gamma, eps1, p_background,
     continuity, stress, xsph_eps, repulsion, transport_coef, drift_correction, mirror_walls,
     surface) = physics
    use_summation = continuity is None
    (lx, ly, periodic_x, periodic_y, wall_bottom, wall_top, u_wall_bottom, u_wall_top) = geometry
    nbr, nbr_count, side, side_image, side_count, scratch, pair_weights = grid[6:]
    if use_summation:
        summation_density(pos, rho, prs, n, h, mass, lx, ly, periodic_x, periodic_y,
                          mirror_walls, nbr, nbr_count, side, side_image, side_count, scratch,
                          pair_weights, rest_density, p0, gamma, eps1, p_background)
    else:
        equation_of_state(rho, prs, n, rest_density, p0, gamma, eps1, p_background)
    if n_total > n:
        fluid_surface_distances(pos, n, surface, side_count)
        solid_boundary_values(pos, vel, rho, prs, n, n_total, h, body_x, body_y, rest_density,
                              p0, gamma, eps1, p_background, lx, ly, periodic_x, periodic_y,
                              nbr, nbr_count, surface)
    fluid_rates(pos, vel, rho, prs, n, mass, h, nu, eta2, body_x, body_y,
                lx, ly, periodic_x, periodic_y, wall_bottom, wall_top,
                continuity, stress, xsph_eps, repulsion, transport_coef, drift_correction,
                mirror_walls, nbr, nbr_count, side, side_image, side_count, scratch, acc, drho,
                xsph)


@njit(cache=True)
def advance(n_steps, dt, state, n, n_total, physics, geometry, grid, skin, guard,
            solid_raster, raster_spacing, sort_spacing):
    """Advance the n fluid particles ``n_steps`` steps of size dt [s]; particles
    n..n_total-1 are fixed solid particles whose boundary values are renewed every step.

    Returns (status, steps done, largest density deviation seen, list rebuilds, culprit,
    time average over the chunk of the mean u_x [m/s]). The time average filters the
    acoustic oscillations of the weakly compressible fluid out of the steady-state test.
    Guard checks run every ``check_every`` steps and after the last step, so a divergence is
    caught within check_every steps of its first sign. sort_spacing > 0 [m]: the fluid
    particles are put back in lattice order (:func:`sort_by_lattice_cell`) at each rebuild.
    """
    (pos, vel, rho, acc, drho, xsph, vel_pred, rho_pred, acc_old, drho_old, prs,
     pos_at_build) = state
    (mass, h, nu, eta2, body_x, body_y, rest_density, p0, gamma, eps1, p_background,
     continuity, stress, xsph_eps, repulsion, transport_coef, drift_correction, mirror_walls,
     surface) = physics
    use_summation = continuity is None
    (lx, ly, periodic_x, periodic_y, wall_bottom, wall_top, u_wall_bottom, u_wall_top) = geometry
    nbr, nbr_count, side, side_image, side_count, scratch, pair_weights = grid[6:]
    max_nbr = list_capacity(grid)
    check_every, max_density_deviation, max_speed = guard
    largest_dev = 0.0
    rebuilds = 0
    sum_mean_u = 0.0
    for step in range(n_steps):
        _drift_predict(pos, vel, rho, acc, drho, xsph, vel_pred, rho_pred, acc_old, drho_old,
                       prs, n, dt, rest_density, p0, gamma, eps1, p_background, lx, ly,
                       periodic_x, periodic_y, use_summation)
        if max_displacement(pos, pos_at_build, n, lx, ly, periodic_x, periodic_y) > 0.5 * skin:
            rebuilds += 1
            if sort_spacing > 0.0:
                sort_by_lattice_cell(state, n, lx, ly, sort_spacing)
            if rebuild_neighbours(pos, pos_at_build, n, n_total, geometry, grid) > max_nbr:
                return STATUS_NEIGHBOUR_OVERFLOW, step + 1, largest_dev, rebuilds, -1, 0.0
        if use_summation:
            # density from the new positions replaces the predicted one (and its pressure)
            summation_density(pos, rho_pred, prs, n, h, mass, lx, ly, periodic_x, periodic_y,
                              mirror_walls, nbr, nbr_count, side, side_image, side_count,
                              scratch, pair_weights, rest_density, p0, gamma, eps1,
                              p_background)
        if n_total > n:
            fluid_surface_distances(pos, n, surface, side_count)
            solid_boundary_values(pos, vel_pred, rho_pred, prs, n, n_total, h, body_x, body_y,
                                  rest_density, p0, gamma, eps1, p_background, lx, ly,
                                  periodic_x, periodic_y, nbr, nbr_count, surface)
        fluid_rates(pos, vel_pred, rho_pred, prs, n, mass, h, nu, eta2, body_x, body_y,
                    lx, ly, periodic_x, periodic_y, wall_bottom, wall_top,
                    continuity, stress, xsph_eps, repulsion, transport_coef, drift_correction,
                    mirror_walls, nbr, nbr_count, side, side_image, side_count, scratch, acc,
                    drho, xsph)
        sum_mean_u += _correct(vel, rho, rho_pred, acc, drho, acc_old, drho_old, n, dt,
                               use_summation) / n
        if (step + 1) % check_every == 0 or step == n_steps - 1:
            status, dev, culprit = guard_check(pos, vel, rho, n, rest_density,
                                               max_density_deviation, max_speed,
                                               ly, wall_bottom, wall_top, solid_raster,
                                               raster_spacing)
            largest_dev = max(largest_dev, dev)
            if status != STATUS_OK:
                return status, step + 1, largest_dev, rebuilds, culprit, 0.0
    return STATUS_OK, n_steps, largest_dev, rebuilds, -1, sum_mean_u / n_steps


def allocate_state(pos, vel, rho):
    """Tuple of the per-particle arrays ``advance`` works on (copies of the inputs)."""
    n = pos.shape[0]
    pos = np.ascontiguousarray(pos, dtype=np.float64).copy()
    vel = np.ascontiguousarray(vel, dtype=np.float64).copy()
    rho = np.ascontiguousarray(rho, dtype=np.float64).copy()
    zeros2 = lambda: np.zeros((n, 2))  # noqa: E731
    return (pos, vel, rho, zeros2(), np.zeros(n), zeros2(), zeros2(), np.zeros(n), zeros2(),
            np.zeros(n), np.zeros((n, PRS_COLUMNS)), pos.copy())
