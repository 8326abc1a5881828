"""The pair passes: per-particle pressure terms, summation density, and the fluid rates
(acceleration, continuity density rate, drift), assembled from the terms of ``terms``.

Each fluid pair is evaluated once and updates both particles (i's own sum, j's share into
a per-thread slice of ``lists.scatter``, so the loop is parallel over tasks of particles
with no write races); the terms are antisymmetric (acceleration, drift) or symmetric
(density rate) in i and j, so linear momentum is conserved to round-off between real
particles. The pairs that update i only (solid particles, mirror images across walls) are
in the side lists.

The rates are taken at the predicted state of :class:`sphcore.state.Particles`
(``velocity_predicted``, ``density_predicted``), which holds the solid particles' boundary
values from :func:`sphcore.boundaries.solid_boundary_values`.
"""

import math
from typing import NamedTuple

import numpy as np
from numba import get_thread_id, njit, prange

from .boundaries import ghost_velocity, lennard_jones
from .jitcache import compiled_only
from .kernel import PAIR_LOOP_FASTMATH, norm_2d, pair_kernel, w_dw_quintic
from .neighbours import image_y, min_image
from .state import SCATTER_COLUMNS, TASK_PARTICLES
from .terms import (artificial_stress, continuity_rate, morris_viscosity, pair_acceleration,
                    pressure_coefficient, store_pressure_terms, transport_velocity_weight,
                    xsph_weight)

# serial: it runs once, at start-up (the steps update the pressure terms in their passes),
# and a parallel loop costs over a second of cold compile per variant (D63)
@compiled_only()
def equation_of_state(density, pressure_table, n, eos):
    """Fill pressure_table[i] = :func:`sphcore.terms.pressure_terms` of the first n
    particles' densities [kg/m^3]."""
    for i in range(n):
        store_pressure_terms(pressure_table, i, density[i], eos)


class Particle(NamedTuple):
    """One particle's values that its pair loop reads for every pair (held in registers)."""

    index: int
    x: float                 # position [m]
    y: float
    u: float                 # predicted velocity [m/s]
    v: float
    rho: float               # predicted density [kg/m^3]
    p_rho2: float            # P / rho^2
    stress_r: float          # R of the artificial stress
    positive: bool           # P > 0
    inv_rho: float
    inv_rho2: float


@njit(cache=True, inline="always")
def particle(particles, i):
    """:class:`Particle` i of the predicted state."""
    pos, vel, prs = particles.position, particles.velocity_predicted, particles.pressure_terms
    return Particle(i, pos[i, 0], pos[i, 1], vel[i, 0], vel[i, 1],
                    particles.density_predicted[i], prs[i, 1], prs[i, 2], prs[i, 0] > 0.0,
                    prs[i, 3], prs[i, 4])


@njit(cache=True, inline="always")
def pair_momentum(me, particles, j, dx, dy, uij, vij, fluid, stress):
    """Pressure (with artificial stress) and viscous acceleration [m/s^2] of pair (i, j) on
    particle i (``me``, a :class:`Particle`) at separation (dx, dy) [m] and relative
    velocity (uij, vij) [m/s]; also W, grad_i W, r and 1/r for the other terms (see
    :func:`sphcore.kernel.pair_kernel`), and the viscous weight [1/s]."""
    prs = particles.pressure_terms
    h = fluid.smoothing_length
    r2, r, inv_r, w, dwdr, gx, gy = pair_kernel(dx, dy, 1.0 / h, norm_2d(h))
    weight = pressure_coefficient(me.p_rho2, prs[j, 1])
    if stress is not None:
        weight += artificial_stress(weight, me.stress_r, prs[j, 2], me.positive, prs[j, 0], w,
                                    stress)
    visc = morris_viscosity(fluid.mass, fluid.viscosity, me.inv_rho, prs[j, 3], r, dwdr, r2,
                            fluid.viscosity_softening)
    fx, fy = pair_acceleration(visc, weight, fluid.mass, uij, vij, gx, gy)
    return fx, fy, w, gx, gy, r, inv_r, visc


@njit(cache=True, inline="always")
def _fluid_pair_sums(particles, me, thread, scratch, fluid, domain, lists, continuity,
                     stress, xsph_eps, transport_coef, implicit):
    """Sums (ax, ay, drho, drift x, drift y) of i over its fluid pairs j > i; j's shares go
    to this thread's slice of ``scratch``, the scatter buffer (passed in: see state.py).
    Each pair's c_ij = minus its viscous weight [1/s] is stored for the implicit viscous
    solve (``implicit``, a :class:`sphcore.viscosity.ImplicitViscosity`): in i's row when
    it is active, in this thread's row otherwise."""
    pos, vel, rho = particles.position, particles.velocity_predicted, particles.density_predicted
    prs, nbr = particles.pressure_terms, lists.pairs
    ax = ay = rate = sx = sy = 0.0
    # an inactive solve's coefficients go to this thread's row, unread: a test in the pair
    # loop instead keeps LLVM from optimising the loop as well (D65)
    row = me.index if implicit.active else thread
    for k in range(lists.pair_count[me.index]):
        j = nbr[me.index, k]
        dx = min_image(me.x - pos[j, 0], domain.lx, domain.periodic_x)
        dy = min_image(me.y - pos[j, 1], domain.ly, domain.periodic_y)
        uij = me.u - vel[j, 0]
        vij = me.v - vel[j, 1]
        fx, fy, w, gx, gy, _, _, visc = pair_momentum(me, particles, j, dx, dy, uij, vij, fluid,
                                                      stress)
        implicit.pair_coefficient[row, k] = -visc
        ax += fx
        ay += fy
        scratch[thread, j, 0] -= fx
        scratch[thread, j, 1] -= fy
        if continuity is not None:
            c = continuity_rate(fluid.mass, uij, vij, gx, gy)
            rate += c
            scratch[thread, j, 2] += c
        if xsph_eps is not None or transport_coef is not None:
            dsx = 0.0
            dsy = 0.0
            if xsph_eps is not None:
                fac = xsph_weight(xsph_eps, fluid.mass, w, me.rho, rho[j])
                dsx -= fac * uij
                dsy -= fac * vij
            if transport_coef is not None:
                fac = transport_velocity_weight(transport_coef * fluid.mass, me.inv_rho2,
                                                prs[j, 4])
                dsx -= fac * gx
                dsy -= fac * gy
            sx += dsx
            sy += dsy
            scratch[thread, j, 3] -= dsx
            scratch[thread, j, 4] -= dsy
    return ax, ay, rate, sx, sy


@njit(cache=True, inline="always")
def _side_pair_sums(particles, me, fluid, domain, lists, continuity, stress, xsph_eps,
                    repulsion, transport_coef, mirror_walls, implicit):
    """Sums (ax, ay, drho, drift x, drift y) of i over its side list: solid
    particles (which also repel fluid closer than the repulsion cutoff) and mirror images
    across walls, with ghost velocities; ``implicit`` as in :func:`_fluid_pair_sums`."""
    pos, vel, rho = particles.position, particles.velocity_predicted, particles.density_predicted
    prs, n_fluid = particles.pressure_terms, lists.side_count.shape[0]
    ax = ay = rate = sx = sy = 0.0
    i = me.index
    for k in range(lists.side_count[i]):
        j = lists.side[i, k]
        uj, vj, yj = vel[j, 0], vel[j, 1], pos[j, 1]
        if mirror_walls is not None:
            image = lists.side_image[i, k]
            yj = image_y(yj, image, domain.ly)
            uj, vj = ghost_velocity(uj, vj, image, mirror_walls.u_bottom, mirror_walls.u_top)
        dx = min_image(me.x - pos[j, 0], domain.lx, domain.periodic_x)
        dy = min_image(me.y - yj, domain.ly, domain.periodic_y)
        uij = me.u - uj
        vij = me.v - vj
        fx, fy, w, gx, gy, r, inv_r, visc = pair_momentum(me, particles, j, dx, dy, uij, vij,
                                                          fluid, stress)
        if implicit.active:
            implicit.side_coefficient[i, k] = -visc
        fluid_j = j < n_fluid          # a mirror image of a fluid particle
        ax += fx
        ay += fy
        if continuity is not None:
            # solid particles do not move: their mirrored velocity is for the viscous
            # (no-slip) term only, the divergence sees the true velocity 0
            if fluid_j:
                rate += continuity_rate(fluid.mass, uij, vij, gx, gy)
            else:
                rate += continuity_rate(fluid.mass, me.u, me.v, gx, gy)
        if xsph_eps is not None and fluid_j:
            fac = xsph_weight(xsph_eps, fluid.mass, w, me.rho, rho[j])
            sx -= fac * uij
            sy -= fac * vij
        if transport_coef is not None:
            fac = transport_velocity_weight(transport_coef * fluid.mass, me.inv_rho2, prs[j, 4])
            sx -= fac * gx
            sy -= fac * gy
        if repulsion is not None and not fluid_j:
            f = lennard_jones(r, repulsion.strength, repulsion.cutoff, repulsion.p1,
                              repulsion.p2) * inv_r
            ax += f * dx
            ay += f * dy
    return ax, ay, rate, sx, sy


@njit(cache=True, inline="always")
def _reduced_sums(scratch, i, fluid):
    """Particle i's sums over the threads' slices, plus the body force; zeroes the slices."""
    ax = fluid.body_force_x
    ay = fluid.body_force_y
    rate = sx = sy = 0.0
    for thread in range(scratch.shape[0]):
        ax += scratch[thread, i, 0]
        ay += scratch[thread, i, 1]
        rate += scratch[thread, i, 2]
        sx += scratch[thread, i, 3]
        sy += scratch[thread, i, 4]
        for c in range(SCATTER_COLUMNS):
            scratch[thread, i, c] = 0.0
    return ax, ay, rate, sx, sy


@compiled_only(fastmath=PAIR_LOOP_FASTMATH)
def _task_pair_sums(task, particles, fluid, domain, lists, continuity, stress, xsph_eps,
                    repulsion, transport_coef, mirror_walls, implicit):
    """The pair sums of fluid particles task * TASK_PARTICLES on (TASK_PARTICLES of them, or
    up to the last), each particle's own into its row of this thread's slice of the scatter
    buffer; the arguments as in :func:`fluid_rates`. A separate serial function, not
    inlined into the parallel loop: it writes arrays read off containers (the implicit
    coefficients), which Numba drops inside a parallel loop (sphcore.state)."""
    scratch = lists.scatter
    thread = get_thread_id()
    n_fluid = lists.side_count.shape[0]
    for i in range(task * TASK_PARTICLES, min((task + 1) * TASK_PARTICLES, n_fluid)):
        me = particle(particles, i)
        ax, ay, rate, sx, sy = _fluid_pair_sums(particles, me, thread, scratch, fluid, domain,
                                                lists, continuity, stress, xsph_eps,
                                                transport_coef, implicit)
        sax = say = srate = ssx = ssy = 0.0
        if lists.side_count[i] > 0:    # most particles have no side list
            sax, say, srate, ssx, ssy = _side_pair_sums(particles, me, fluid, domain, lists,
                                                        continuity, stress, xsph_eps,
                                                        repulsion, transport_coef,
                                                        mirror_walls, implicit)
        scratch[thread, i, 0] += ax + sax
        scratch[thread, i, 1] += ay + say
        scratch[thread, i, 2] += rate + srate
        scratch[thread, i, 3] += sx + ssx
        scratch[thread, i, 4] += sy + ssy


@compiled_only(parallel=True, fastmath=PAIR_LOOP_FASTMATH)
def fluid_rates(particles, fluid, domain, lists, continuity, stress, xsph_eps, repulsion,
                transport_coef, mirror_walls, implicit):
    """Fill acceleration [m/s^2], density_rate [kg/(m^3 s)] (continuity density only) and
    drift [m/s] (XSPH and transport velocity) of the fluid particles, from the predicted
    state. The optional terms (fields of :class:`sphcore.state.Terms`) are None when off
    (or at zero strength: ``compiled_terms``, simulation.scheme_terms): continuity,
    artificial stress, XSPH eps, wall repulsion, transport coefficient (p_b dt_a / 2
    [Pa s]) and mirror walls; with implicit viscosity (``implicit`` active)
    the pairs' viscous coefficients are stored for its solve.

    First pass: every fluid particle's pair sums, its own and its partners' shares, into
    the per-thread scatter buffer; second pass: the threads' sums reduced into the rates,
    with the body force and the repulsion of the walls."""
    scratch = lists.scatter
    acc, drho, drift = particles.acceleration, particles.density_rate, particles.drift
    n_fluid = lists.side_count.shape[0]
    for task in prange((n_fluid + TASK_PARTICLES - 1) // TASK_PARTICLES):
        _task_pair_sums(np.int64(task), particles, fluid, domain, lists, continuity, stress,
                        xsph_eps, repulsion, transport_coef, mirror_walls, implicit)
    for i in prange(n_fluid):
        ax, ay, rate, sx, sy = _reduced_sums(scratch, i, fluid)
        if repulsion is not None:
            yi = particles.position[i, 1]
            if domain.wall_bottom:
                ay += lennard_jones(yi, repulsion.strength, repulsion.cutoff, repulsion.p1,
                                    repulsion.p2)
            if domain.wall_top:
                ay -= lennard_jones(domain.ly - yi, repulsion.strength, repulsion.cutoff,
                                    repulsion.p1, repulsion.p2)
        acc[i, 0] = ax
        acc[i, 1] = ay
        if continuity is not None:
            drho[i] = rate
        drift[i, 0] = sx
        drift[i, 1] = sy


@njit(cache=True, inline="always")
def _kernel_sum(particles, i, thread, inv_h, norm, domain, lists, mirror_walls, scratch,
                pair_weights):
    """sum_j W_ij [1/m^2] of fluid particle i over all its neighbours; its fluid partners'
    W go to this thread's slice of ``scratch``, after the gather loop, from its row of
    ``pair_weights``. inv_h = 1/h [1/m], norm the kernel's normalisation [1/m^2]."""
    pos, nbr = particles.position, lists.pairs
    xi = pos[i, 0]
    yi = pos[i, 1]
    total = 0.0
    count = lists.pair_count[i]
    for k in range(count):
        j = nbr[i, k]
        dx = min_image(xi - pos[j, 0], domain.lx, domain.periodic_x)
        dy = min_image(yi - pos[j, 1], domain.ly, domain.periodic_y)
        w, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)  # 0 beyond 3h
        total += w
        pair_weights[thread, k] = w
    for k in range(count):
        scratch[thread, nbr[i, k], 0] += pair_weights[thread, k]
    for k in range(lists.side_count[i]):
        j = lists.side[i, k]
        yj = pos[j, 1]
        if mirror_walls is not None:
            yj = image_y(yj, lists.side_image[i, k], domain.ly)
        dx = min_image(xi - pos[j, 0], domain.lx, domain.periodic_x)
        dy = min_image(yi - yj, domain.ly, domain.periodic_y)
        w, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)
        total += w
    return total


@compiled_only(parallel=True, fastmath=True)
def summation_density(particles, fluid, eos, domain, lists, mirror_walls):
    """density_predicted_i = sum_j m W_ij [kg/m^3] over all neighbours (fluid, solid and
    wall images) and the particle itself, for the fluid particles, and their pressure terms.

    Depends on positions only, so it cannot drift; the solid particles and the mirror
    images complete the kernel support at solid surfaces and walls. mirror_walls is None in
    a scene without walls. The partners' shares are scattered after i's gather loop: with
    the scatter inside the gather loop the pass cost about what the gathers alone and the
    scatter alone cost, one after the other (docs/decisions.md)."""
    scratch, pair_weights = lists.scatter, lists.pair_weights
    rho, prs = particles.density_predicted, particles.pressure_terms
    # hoisted: computed inside the loop, fast-math could round them differently
    inv_h = 1.0 / fluid.smoothing_length
    norm = norm_2d(fluid.smoothing_length)
    n_fluid = lists.side_count.shape[0]
    for i in prange(n_fluid):
        thread = get_thread_id()
        scratch[thread, i, 0] += _kernel_sum(particles, i, thread, inv_h, norm, domain, lists,
                                             mirror_walls, scratch, pair_weights)
    self_w = norm * (3.0**5 - 6.0 * 2.0**5 + 15.0)     # W(0)
    for i in prange(n_fluid):
        total = self_w
        for thread in range(scratch.shape[0]):
            total += scratch[thread, i, 0]
            scratch[thread, i, 0] = 0.0
        rho[i] = fluid.mass * total
        store_pressure_terms(prs, i, rho[i], eos)
