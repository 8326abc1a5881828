"""Boundary treatments: mirror-ghost wall velocities, Lennard-Jones repulsion, and the
no-slip boundary values of solid particles (periodic edges are handled by the wrap in the
integrator's drift and by minimum-image distances).

Walls are the lines y = 0 and y = ly of a channel. Their ghosts are the mirror images of the
real particles (see ``neighbours``): same density and pressure, velocity reflected about the
wall velocity, v_ghost = (2 U_wall - u, -v). For a fixed wall (U_wall = 0) this is the opposite
velocity, which puts the no-slip condition on the wall line half a spacing from the first row.

Solid particles (porous skeletons) take boundary values from their fluid neighbours every
step (Adami et al. 2012), with the no-slip either Adami's or extrapolated to the true
surface (:func:`solid_boundary_values`).
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange

from .eos import density_from_pressure
from .jitcache import compiled_only
from .kernel import PAIR_LOOP_FASTMATH, norm_2d, w_dw_quintic
from .neighbours import IMAGE_BOTTOM, IMAGE_TOP, min_image
from .terms import store_pressure_terms


@njit(cache=True, inline="always")
def ghost_velocity(u, v, image, u_wall_bottom, u_wall_top):
    """Velocity [m/s] of the mirror image of a particle with velocity (u, v)."""
    if image == IMAGE_BOTTOM:
        return 2.0 * u_wall_bottom - u, -v
    if image == IMAGE_TOP:
        return 2.0 * u_wall_top - u, -v
    return u, v


@njit(cache=True, inline="always")
def lennard_jones(distance, strength, cutoff, p1, p2):
    """Repulsive acceleration magnitude [m/s^2] at a distance [m] from a wall.

    f = D [(r0/r)^p1 - (r0/r)^p2] / r for r <= r0 (the paper's D [..] x / r^2 with |x| = r),
    0 beyond; strength D in m^2/s^2, cutoff r0 in m. The force is directed away from the wall.
    """
    if distance >= cutoff or distance <= 0.0:
        return 0.0
    s = cutoff / distance
    return strength * (s**p1 - s**p2) / distance


@njit(cache=True, inline="always")
def surface_distance_at(x, y, distance, spacing):
    """Signed distance [m] to the solid surface at (x, y) [m]: bilinear interpolation of the
    periodic raster ``distance[j, i]`` sampled at ((i + 1/2) spacing, (j + 1/2) spacing)."""
    ny, nx = distance.shape
    fx = x / spacing - 0.5
    fy = y / spacing - 0.5
    i0 = int(math.floor(fx))
    j0 = int(math.floor(fy))
    tx = fx - i0
    ty = fy - j0
    i0 %= nx
    j0 %= ny
    i1 = (i0 + 1) % nx
    j1 = (j0 + 1) % ny
    return ((1.0 - ty) * ((1.0 - tx) * distance[j0, i0] + tx * distance[j0, i1])
            + ty * ((1.0 - tx) * distance[j1, i0] + tx * distance[j1, i1]))


@njit(cache=True, fastmath=True)
def surface_distances(points, distance, spacing):
    """:func:`surface_distance_at` [m] of each of points (n, 2) [m]."""
    out = np.empty(points.shape[0])
    for k in range(points.shape[0]):
        out[k] = surface_distance_at(points[k, 0], points[k, 1], distance, spacing)
    return out


@compiled_only(parallel=True, fastmath=True)
def _fluid_distances(position, side_count, surface):
    out = surface.fluid_distance
    for f in prange(side_count.shape[0]):
        if side_count[f] > 0:
            out[f] = max(surface_distance_at(position[f, 0], position[f, 1], surface.distance,
                                             surface.spacing), surface.min_distance)


@compiled_only()
def fluid_surface_distances(position, side_count, surface):
    """Fill surface.fluid_distance[f] = max(d(x_f), min_distance) [m], once per step, for
    the fluid particles f that have a solid neighbour in their list (side_count[f] > 0: in
    a periodic cell the side lists hold solid particles only). :func:`solid_boundary_values`
    reads it at the fluid neighbours of solid particles only, so the rest of the fluid (94%
    of it in the cylinder cell at 128 across) is skipped. Nothing when ``surface`` (a
    SurfaceNoSlip) is None: the parallel loop is a function of its own, compiled only for a
    surface."""
    if surface is not None:
        _fluid_distances(position, side_count, surface)


class ShepardSums(NamedTuple):
    """Kernel-weighted sums over a solid particle's fluid neighbours f (weights W_wf)."""

    weight: float            # sum W
    u: float                 # sum W u_f  [m/s]
    v: float
    pressure: float          # sum W (P_f + rho_f b . (x_w - x_f))  [Pa]
    distance: float          # sum W d_f  [m], d_f the fluid distance to the surface
    d2: float                # sum W d_f^2, d_f^3, d_f^4 (quadratic fit)
    d3: float
    d4: float
    u1: float                # sum W d_f u_f, sum W d_f^2 u_f
    u2: float
    v1: float
    v2: float


@compiled_only(fastmath=PAIR_LOOP_FASTMATH)
def shepard_sums(particles, w, n_fluid, fluid, domain, lists, surface, inv_h, norm):
    """:class:`ShepardSums` of solid particle w from the predicted state; the distance
    sums stay 0 when ``surface`` is None (Adami's no-slip). inv_h = 1/h [1/m], norm the
    kernel's normalisation [1/m^2]."""
    pos, vel = particles.position, particles.velocity_predicted
    rho, prs = particles.density_predicted, particles.pressure_terms
    xw, yw = pos[w, 0], pos[w, 1]
    sw = su = sv = sp = sd = s2 = s3 = s4 = su1 = su2 = sv1 = sv2 = 0.0
    for k in range(lists.pair_count[w]):
        f = lists.pairs[w, k]
        if f >= n_fluid:
            continue
        dx = min_image(xw - pos[f, 0], domain.lx, domain.periodic_x)
        dy = min_image(yw - pos[f, 1], domain.ly, domain.periodic_y)
        wgt, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)  # 0 beyond 3h
        sw += wgt
        su += vel[f, 0] * wgt
        sv += vel[f, 1] * wgt
        sp += (prs[f, 0] + rho[f] * (fluid.body_force_x * dx + fluid.body_force_y * dy)) * wgt
        if surface is not None:
            d = surface.fluid_distance[f]
            sd += wgt * d
            wd = wgt * d
            wd2 = wd * d
            s2 += wd2
            s3 += wd2 * d
            s4 += wd2 * d * d
            su1 += wd * vel[f, 0]
            su2 += wd2 * vel[f, 0]
            sv1 += wd * vel[f, 1]
            sv2 += wd2 * vel[f, 1]
    return ShepardSums(sw, su, sv, sp, sd, s2, s3, s4, su1, su2, sv1, sv2)


@njit(cache=True, inline="always")
def hydrostatic_pressure(sums, eos):
    """Solid-particle pressure [Pa] (Adami et al. 2012, with the body force's hydrostatic
    correction): P_w = sum_f (P_f + rho_f b . (x_w - x_f)) W / sum W, clipped at
    P_background - 0.9 P0 to keep rho_w > 0."""
    return max(sums.pressure / sums.weight, eos.background_pressure - 0.9 * eos.reference_pressure)


@njit(cache=True, inline="always")
def extrapolation_ratio(depth, weight, distance, max_ratio):
    """d_w / d_f of the linear no-slip, capped at max_ratio: depth d_w [m] of the solid
    particle, and d_f = distance / weight [m] the Shepard mean distance of its fluid
    neighbours from the surface (sums of W d_f and of W)."""
    return min(depth * weight / distance, max_ratio)


@njit(cache=True, inline="always")
def linear_no_slip(sums, solid_index, surface):
    """Solid velocity [m/s] from the fluid's Shepard mean v~ = sum W v_f / sum W.

    Adami et al. (2012) (``surface`` None): vel_w = -v~, the no-slip half-way between the
    particles. Extrapolated to the true surface (``surface`` a SurfaceNoSlip): v~ is the
    velocity at the mean distance d_f = sum W d_f / sum W from it, so extrapolating
    linearly through zero at the surface to the particle's depth d_w gives
    vel_w = -min(d_w / d_f, max_ratio) v~, exact for a velocity linear in the wall
    distance. ``solid_index``: the particle's index among the solid particles."""
    ratio = 1.0
    if surface is not None:
        ratio = extrapolation_ratio(surface.solid_depth[solid_index], sums.weight,
                                    sums.distance, surface.max_ratio)
    return -ratio * sums.u / sums.weight, -ratio * sums.v / sums.weight


@njit(cache=True, inline="always")
def quadratic_no_slip(sums, depth, linear_u, linear_v, min_spread):
    """Solid velocity [m/s] from a kernel-weighted least-squares fit v = a n + c n^2 of the
    fluid neighbours' velocities in their distance n from the surface (through zero at
    it): vel_w = -a d_w + c d_w^2, exact for a parabolic throat profile, where the linear
    extrapolation under-drags at second order. Its departure from the linear value is
    bounded by half of it (unbounded, the cylinder cell at 128 across stopped on the
    density guard); where the fit is ill-conditioned (the neighbours' distances spread over
    less than min_spread [m]) the linear value is kept."""
    det = sums.d2 * sums.d4 - sums.d3 * sums.d3
    # det / d2^2 is the variance of n under the weights W n^2
    if not det > min_spread * min_spread * sums.d2 * sums.d2:
        return linear_u, linear_v
    au = (sums.u1 * sums.d4 - sums.u2 * sums.d3) / det
    cu = (sums.u2 * sums.d2 - sums.u1 * sums.d3) / det
    av = (sums.v1 * sums.d4 - sums.v2 * sums.d3) / det
    cv = (sums.v2 * sums.d2 - sums.v1 * sums.d3) / det
    du = (-au * depth + cu * depth * depth) - linear_u
    dv = (-av * depth + cv * depth * depth) - linear_v
    lim = 0.5 * math.sqrt(linear_u * linear_u + linear_v * linear_v)
    size = math.sqrt(du * du + dv * dv)
    if size > lim:
        du *= lim / size
        dv *= lim / size
    return linear_u + du, linear_v + dv


@compiled_only(parallel=True, fastmath=PAIR_LOOP_FASTMATH)
def solid_boundary_values(particles, n_fluid, fluid, eos, domain, lists, surface):
    """Boundary values of the fixed solid particles n_fluid.. in the predicted state.

    Pressure by :func:`hydrostatic_pressure`, density from the inverse Tait equation of
    P_w - P_background, velocity by the no-slip: :func:`linear_no_slip` (Adami's when
    ``surface`` is None, else extrapolated to the true surface) and, with a surface,
    :func:`quadratic_no_slip`. A solid particle with no fluid neighbour gets zero velocity
    and the background pressure. Solid particles exist only in fully periodic cells, so
    their lists hold no mirror images. ``surface``: SurfaceNoSlip or None.
    """
    vel, rho = particles.velocity_predicted, particles.density_predicted
    prs = particles.pressure_terms
    inv_h = 1.0 / fluid.smoothing_length
    norm = norm_2d(fluid.smoothing_length)
    for w in prange(n_fluid, particles.position.shape[0]):
        sums = shepard_sums(particles, w, n_fluid, fluid, domain, lists, surface, inv_h, norm)
        if sums.weight > 0.0:
            p = hydrostatic_pressure(sums, eos)
            u, v = linear_no_slip(sums, w - n_fluid, surface)
            if surface is not None:
                u, v = quadratic_no_slip(sums, surface.solid_depth[w - n_fluid], u, v,
                                         surface.min_spread)
        else:
            p = eos.background_pressure
            u = v = 0.0
        vel[w, 0] = u
        vel[w, 1] = v
        rho[w] = density_from_pressure(p - eos.background_pressure, eos.rest_density,
                                       eos.reference_pressure, eos.gamma)
        store_pressure_terms(prs, w, rho[w], eos)
        # the transport velocity sees solid particles where they sit, on the initial
        # lattice at the rest density
        prs[w, 4] = 1.0 / (eos.rest_density * eos.rest_density)
