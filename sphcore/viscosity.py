"""Implicit viscosity: the Morris viscous term taken at the new velocity, trapezoidal in time
(Crank-Nicolson), solved matrix-free by Jacobi sweeps over the Verlet lists.

The explicit step (``integrator``) ends with the trapezoidal velocity
    v_T = v^n + dt/2 (a^n + a^{n+1}(v*)),
whose viscous part at n+1 is taken at the predicted velocity v*. Taking it at v^{n+1}
instead gives v^{n+1} = v_T + dt/2 L (v^{n+1} - v*), L the Morris operator
(L v)_i = sum_j c_ij (v_j - v_i) with c_ij = -m nu (1/rho_i + 1/rho_j) r dW/dr / (r^2 + eta^2)
> 0, frozen at the predicted state. So the correction e = v^{n+1} - v* solves
    (1 + dt/2 D_i) e_i - dt/2 sum_j c_ij s_j e_j = (v_T - v*)_i,     D_i = sum_j c_ij,
with s_j = 1 for a fluid partner, -1 for a mirror image across a wall (its ghost velocity
2 U - u is minus the partner's in the difference e), and for a solid particle w its no-slip
velocity's change, e_w = -r_w sum_f W_wf e_f / sum_f W_wf over its fluid neighbours f, r_w
the linear extrapolation ratio of :func:`sphcore.boundaries.linear_no_slip` (the quadratic
no-slip's bounded correction is left out of the solve). With e_w = 0 instead (the boundary
value lagged, explicit) cells diverged at Fourier numbers of 0.30-0.48 (D49). Solved
exactly, on v' = -lambda v this step multiplies v by
(2 - z) / (2 + z), z = lambda dt: the Crank-Nicolson factor, stable for every dt. The
system is diagonally dominant (|off-diagonal| = dt/2 D_i against 1 + dt/2 D_i), so Jacobi
sweeps from e = v_T - v* converge at the rate (dt/2 D) / (1 + dt/2 D) per sweep; with a
fixed number of sweeps the step is stable only up to a Fourier number nu dt / h^2 of
about 0.7 for the stiffest modes (one sweep, D48), hence the time-step criterion
``time_step.viscous_implicit`` in place of the explicit ``viscous`` one (``viscous_solid``
in scenes with solid particles under the surface no-slip).
"""

import math
from typing import NamedTuple

import numpy as np
from numba import config, get_thread_id, njit, prange

from .boundaries import extrapolation_ratio
from .jitcache import compiled_only
from .kernel import PAIR_LOOP_FASTMATH, norm_2d, w_dw_quintic
from .neighbours import min_image


class ImplicitViscosity(NamedTuple):
    """Parameters and work arrays of the implicit viscous solve (SI units).

    Every run has one, ``active`` or not (explicit viscosity: the scheme does not take
    the term implicitly, or another limit than the viscous one sets dt). A runtime switch
    rather than None keeps both in one compiled variant of the pair loops: None would
    compile the whole rate pass twice per scheme (docs/decisions.md, D48)."""

    active: bool                     # this run takes the viscous term implicitly
    sweeps: int                      # Jacobi sweeps per step
    half_dt: float                   # dt / 2 [s]
    # (n_fluid, width) c_ij [1/s] of the fluid rows of lists.pairs; inactive: (threads,
    # width), a row per Numba thread that the rate pass writes and nothing reads
    pair_coefficient: np.ndarray
    side_coefficient: np.ndarray     # (n_fluid, width) c_ij [1/s] of lists.side
    diagonal: np.ndarray             # (n_fluid,) D_i = sum_j c_ij [1/s]
    correction: np.ndarray           # (n_fluid, 2) e [m/s], the current iterate
    correction_next: np.ndarray      # (n_fluid, 2) [m/s], the next one
    right_side: np.ndarray           # (n_fluid, 2) v_T - v* [m/s]
    solid_weight: np.ndarray         # (n_solid, width) -r_w W_wf / sum W of lists.pairs [1]
    solid_correction: np.ndarray     # (n_solid, 2) e_w [m/s] of the current iterate


def allocate(active, sweeps, dt, n_fluid, n_solid, width):
    """Zeroed :class:`ImplicitViscosity` for ``sweeps`` Jacobi sweeps at time step dt [s]
    for n_fluid fluid and n_solid solid particles and lists of ``width``; an inactive one
    holds 1-row arrays that nothing reads, and a row per Numba thread of pair coefficients,
    which the rate pass writes either way (:func:`sphcore.rates._fluid_pair_sums`). An
    active solve needs at least one sweep: the last one applies the correction."""
    if active and int(sweeps) < 1:
        raise ValueError(f"implicit_viscosity.sweeps = {sweeps}: an active implicit viscous "
                         "solve takes at least 1 sweep")
    pair_rows = n_fluid if active else config.NUMBA_NUM_THREADS
    pair_coefficient = np.zeros((pair_rows, width))
    if not active:
        n_fluid = n_solid = width = 1
    n_solid = max(n_solid, 1)
    return ImplicitViscosity(
        active=bool(active), sweeps=int(sweeps), half_dt=float(0.5 * dt),
        pair_coefficient=pair_coefficient, side_coefficient=np.zeros((n_fluid, width)),
        diagonal=np.zeros(n_fluid), correction=np.zeros((n_fluid, 2)),
        correction_next=np.zeros((n_fluid, 2)), right_side=np.zeros((n_fluid, 2)),
        solid_weight=np.zeros((n_solid, width)), solid_correction=np.zeros((n_solid, 2)))


@compiled_only(fastmath=PAIR_LOOP_FASTMATH)
def _solid_weights(particles, n_fluid, fluid, domain, lists, implicit, surface):
    """Fill implicit.solid_weight[w - n_fluid, k] = -r_w W_wf / sum_f W_wf for each fluid
    neighbour f = lists.pairs[w, k] of each solid particle w: the no-slip's linear map from
    the fluid's velocity change to the solid's (r_w = 1 for Adami's no-slip, ``surface``
    None). Serial: the solid particles are few beside the fluid."""
    pos = particles.position
    inv_h = 1.0 / fluid.smoothing_length
    norm = norm_2d(fluid.smoothing_length)
    weight = implicit.solid_weight
    for w in range(n_fluid, pos.shape[0]):
        row = w - n_fluid
        total = distance = 0.0
        for k in range(lists.pair_count[w]):
            f = lists.pairs[w, k]
            weight[row, k] = 0.0
            if f >= n_fluid:
                continue
            dx = min_image(pos[w, 0] - pos[f, 0], domain.lx, domain.periodic_x)
            dy = min_image(pos[w, 1] - pos[f, 1], domain.ly, domain.periodic_y)
            wgt, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)
            weight[row, k] = wgt
            total += wgt
            if surface is not None:
                distance += wgt * surface.fluid_distance[f]
        if total <= 0.0:
            continue                  # no fluid neighbour: its velocity stays 0
        ratio = 1.0
        if surface is not None:
            ratio = extrapolation_ratio(surface.solid_depth[row], total, distance,
                                        surface.max_ratio)
        scale = -ratio / total
        for k in range(lists.pair_count[w]):
            weight[row, k] *= scale


@compiled_only()
def _solid_corrections(n_fluid, n_solid, lists, implicit, current):
    """e_w [m/s] of each solid particle from the fluid iterate ``current``."""
    weight, out = implicit.solid_weight, implicit.solid_correction
    for row in range(n_solid):
        w = n_fluid + row
        ex = ey = 0.0
        for k in range(lists.pair_count[w]):
            f = lists.pairs[w, k]
            if f < n_fluid:
                ex += weight[row, k] * current[f, 0]
                ey += weight[row, k] * current[f, 1]
        out[row, 0] = ex
        out[row, 1] = ey


@compiled_only(parallel=True, fastmath=PAIR_LOOP_FASTMATH)
def _sweep(particles, lists, implicit, current, following, first, last):
    """One Jacobi sweep: ``following`` from ``current`` (both (n_fluid, 2) [m/s]); the
    ``first`` sweep of a step also sums the diagonal D_i of the step's coefficients, the
    ``last`` one applies the correction (:func:`apply_correction`) and returns the sum of
    u_x [m/s] (0 otherwise). A side-list entry below n_fluid is a mirror image of a fluid
    particle (a channel), one above it a solid particle (a porous cell): told apart by
    index, so one compiled sweep serves both kinds of scene. The correction is applied in
    the sweep's own parallel loop: a serial pass after a parallel one reads and writes the
    rows the other threads have just written, which costs as much as the sweep (D65)."""
    nbr, side, scratch = lists.pairs, lists.side, lists.scatter
    pair_c, side_c, diagonal = (implicit.pair_coefficient, implicit.side_coefficient,
                                implicit.diagonal)
    solid_e = implicit.solid_correction
    n_fluid = lists.side_count.shape[0]
    for i in prange(n_fluid):
        thread = get_thread_id()
        ex, ey = current[i, 0], current[i, 1]
        sx = sy = total = 0.0
        for k in range(lists.pair_count[i]):
            j = nbr[i, k]
            c = pair_c[i, k]
            sx += c * current[j, 0]
            sy += c * current[j, 1]
            scratch[thread, j, 0] += c * ex
            scratch[thread, j, 1] += c * ey
            if first:
                total += c
                scratch[thread, j, 2] += c
        for k in range(lists.side_count[i]):
            c = side_c[i, k]
            if first:
                total += c
            j = side[i, k]
            if j < n_fluid:
                # a mirror image: its ghost velocity 2 U - u differs by -e from the partner's
                sx -= c * current[j, 0]
                sy -= c * current[j, 1]
            else:
                # a solid particle: its no-slip velocity follows the fluid's
                sx += c * solid_e[j - n_fluid, 0]
                sy += c * solid_e[j - n_fluid, 1]
        scratch[thread, i, 0] += sx
        scratch[thread, i, 1] += sy
        scratch[thread, i, 2] += total
    half_dt = implicit.half_dt
    rhs = implicit.right_side
    vel, pred, acc = particles.velocity, particles.velocity_predicted, particles.acceleration
    inv_half_dt = 1.0 / half_dt
    total_u = 0.0
    for i in prange(n_fluid):
        sx = sy = total = 0.0
        for thread in range(scratch.shape[0]):
            sx += scratch[thread, i, 0]
            sy += scratch[thread, i, 1]
            total += scratch[thread, i, 2]
            scratch[thread, i, 0] = 0.0
            scratch[thread, i, 1] = 0.0
            scratch[thread, i, 2] = 0.0
        if first:
            diagonal[i] = total
        inv = 1.0 / (1.0 + half_dt * diagonal[i])
        following[i, 0] = (rhs[i, 0] + half_dt * sx) * inv
        following[i, 1] = (rhs[i, 1] + half_dt * sy) * inv
        if last:
            total_u += apply_correction(vel, pred, acc, rhs, following, i, inv_half_dt)
    return total_u


@njit(cache=True, inline="always")
def store_right_side(velocity, predicted, right_side, correction, i):
    """Particle i's right side r = v_T - v* [m/s] of the implicit equation, and the first
    iterate e = r (``correction``), from the trapezoidal velocity v_T (``velocity``) and the
    predicted one."""
    for c in range(2):
        right_side[i, c] = velocity[i, c] - predicted[i, c]
        correction[i, c] = right_side[i, c]


@njit(cache=True, inline="always")
def apply_correction(velocity, predicted, acceleration, right_side, correction, i,
                     inv_half_dt):
    """v^{n+1} = v* + e for particle i, and the step's acceleration made the one at v^{n+1}:
    a += L e, with L e = (e - r) / (dt/2) from the implicit equation. Without it the next
    step's predictor and trapezoid would take the viscous acceleration at v*, whose explicit
    error grows without bound beyond the viscous limit (growth 2.8 per step at z = 3); with
    it the step is Crank-Nicolson's. inv_half_dt = 2 / dt [1/s]. Returns u_x^{n+1} [m/s]."""
    for c in range(2):
        velocity[i, c] = predicted[i, c] + correction[i, c]
        acceleration[i, c] += (correction[i, c] - right_side[i, c]) * inv_half_dt
    return velocity[i, 0]


@compiled_only()
def implicit_viscous_correction(particles, n, fluid, domain, lists, implicit, solids,
                                surface):
    """Replace the n fluid particles' explicit trapezoidal velocity by the implicit one
    (module docstring), after ``implicit.sweeps`` Jacobi sweeps with the coefficients that
    the step's rate pass stored (``rates.fluid_rates``); ``solids`` (None in a scene
    without solid particles) and ``surface`` as in :class:`sphcore.state.Terms`. Returns
    the sum of u_x [m/s]."""
    n_solid = particles.position.shape[0] - n
    if solids is not None:
        _solid_weights(particles, n, fluid, domain, lists, implicit, surface)
    current, following = implicit.correction, implicit.correction_next
    total_u = 0.0
    for sweep in range(implicit.sweeps):
        if solids is not None:
            _solid_corrections(n, n_solid, lists, implicit, current)
        total_u = _sweep(particles, lists, implicit, current, following, sweep == 0,
                         sweep == implicit.sweeps - 1)
        current, following = following, current
    return total_u
