"""SPH rates of change: continuity, momentum (pressure, artificial stress, Morris viscosity,
body force, wall repulsion) and the XSPH velocity correction, in one pair pass.

Each fluid pair is evaluated once and updates both particles (i's own sum, j's share into a
per-thread buffer, so the loop is parallel over i with no write races); the formulas are
antisymmetric, so linear momentum is conserved to round-off between real particles.

Equations (paper section 1, Morris et al. 1997):
  d rho_i/dt = sum_j m_j v_ij . grad_i W_ij
  d v_i/dt   = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + R_ij f_ij^n) grad_i W_ij
               + sum_j m_j (mu_i + mu_j) (x_ij . grad_i W_ij) v_ij / (rho_i rho_j (r_ij^2 + eta^2))
               + b + wall repulsion
  XSPH:        dx_i/dt = v_i - eps sum_j m_j / rho_bar_ij v_ij W_ij
  transport velocity (Adami et al. 2013), added to dx_i/dt:
               - (dt/2) p_b sum_j m_j (1/rho_i^2 + 1/rho_j^2) grad_i W_ij
               a background pressure p_b that acts on the particle positions only: it
               drives particles from crowded to sparse places and so keeps the
               distribution uniform where the flow would shear it into clumps and voids
               (behind obstacles, at corners), without entering the momentum balance.
  drift correction (optional, off in the study): Adami et al. (2013)'s momentum term for
               the particles' drift dv off v (transport velocity and XSPH),
               + sum_j m (A_i + A_j) / (rho_i rho_j) . grad_i W_ij,  A = rho v (x) dv
with mu = rho nu, eta^2 = (viscosity softening) h^2, f_ij = W(r_ij) / W(dp) and the
artificial stress R_ij of Monaghan (2000) / Gray et al. (2001):
  R_i = eps1 |P_i| / rho_i^2 if P_i < 0 else 0, R_ij = R_i + R_j,
  R_ij = eps2 (P_i/rho_i^2 + P_j/rho_j^2) where P_i > 0 and P_j > 0.
"""

import math

import numpy as np

from numba import config, get_thread_id, njit, prange

from .boundaries import ghost_velocity, lennard_jones
from .eos import density_from_pressure, pressure
from .kernel import norm_2d, w_dw_quintic
from .neighbours import image_y, min_image


@njit(cache=True, inline="always")
def _stress_coefficient(p, rho, eps1):
    """Monaghan's R_i [m^5/(kg s^2)] for negative pressure, 0 otherwise."""
    if p < 0.0:
        return eps1 * (-p) / (rho * rho)
    return 0.0


@njit(cache=True, inline="always")
def _int_power(x, n):
    """x^n for a small non-negative integer n, by repeated multiplication."""
    result = 1.0
    for _ in range(n):
        result *= x
    return result


PRS_COLUMNS = 5   # per particle: P, P/rho^2, R, 1/rho, 1/rho^2 (see pressure_terms)


@njit(cache=True, inline="always")
def pressure_terms(rho, rest_density, p0, gamma, eps1, p_background):
    """(P [Pa], P/rho^2, R, 1/rho, 1/rho^2) of one particle: what its neighbours read in the
    pair loop (the reciprocals spare the pair loop a division per pair and term).

    P includes the background pressure [Pa]: a constant that changes no pressure gradient of
    the continuum but keeps the particle pressures positive, so that neighbours repel
    instead of clumping where the flow lowers the pressure (tensile instability, e.g. in
    wakes and at solid surfaces)."""
    p = pressure(rho, rest_density, p0, gamma) + p_background
    inv_rho = 1.0 / rho
    inv_rho2 = inv_rho * inv_rho
    return p, p * inv_rho2, _stress_coefficient(p, rho, eps1), inv_rho, inv_rho2


@njit(cache=True, parallel=True)
def equation_of_state(rho, prs, n, rest_density, p0, gamma, eps1, p_background):
    """Fill prs[i] = :func:`pressure_terms` of the first n particles."""
    for i in prange(n):
        (prs[i, 0], prs[i, 1], prs[i, 2], prs[i, 3],
         prs[i, 4]) = pressure_terms(rho[i], rest_density, p0, gamma, eps1, p_background)


# fast-math without reassociation ("reassoc"): the pair sums keep their order, which keeps
# LLVM from vectorising the neighbour loop into gathers. Where no inner loop of its own
# (f^n of the artificial stress) stopped it, that vectorised loop measured 2.7x slower
# (1,010 against 375 us per pass at 40 x 40).
PAIR_LOOP_FASTMATH = {"nnan", "ninf", "nsz", "arcp", "contract", "afn"}


@njit(cache=True, inline="always")
def _pair_force(dx, dy, uij, vij, inv_h, norm, mass, nu, eta2, pi_rho2, ri, positive_i,
                inv_rhoi, pj, pj_rho2, rj, inv_rhoj, stress):
    """Pressure (with artificial stress) and viscous acceleration [m/s^2] of pair (i, j) on
    i, at separation (dx, dy) [m] and relative velocity (uij, vij) [m/s]; also W [1/m^2],
    grad_i W [1/m^3], r [m] and 1/r [1/m] for the other terms. j's share of a fluid pair is minus
    the acceleration."""
    r2 = dx * dx + dy * dy
    # no test of the support: the kernel is exactly zero beyond it, and a branch per pair
    # would be mispredicted once the lattice is sheared (see kernel.py)
    r = math.sqrt(r2)
    inv_r = 1.0 / max(r, 1e-300)     # coincident particles: a zero gradient
    w, dwdr = w_dw_quintic(r, inv_h, norm)
    gx = dwdr * inv_r * dx
    gy = dwdr * inv_r * dy
    pterm = pi_rho2 + pj_rho2
    if stress is not None:
        # a select, not a branch: the pressure signs of the pair flip at random where the
        # pressure is near zero, so a branch would be mispredicted
        rij = ri + rj
        both_positive = positive_i & (pj > 0.0)
        rij = stress[0] * pterm if both_positive else rij
        pterm += rij * _int_power(w * stress[2], stress[1])
    # (mu_i + mu_j) / (rho_i rho_j) = nu (1/rho_i + 1/rho_j)
    visc = mass * nu * (inv_rhoi + inv_rhoj) * r * dwdr / (r2 + eta2)
    return visc * uij - mass * pterm * gx, visc * vij - mass * pterm * gy, w, gx, gy, r, inv_r


# per particle, the sums a pair loop scatters to the other particle of each fluid pair:
# acceleration x, y, density rate, drift x, y (see :func:`fluid_rates`)
SCATTER_COLUMNS = 5


def scatter_buffer(n_fluid):
    """Zeroed per-thread sums (threads, n_fluid, SCATTER_COLUMNS) for the pair loops: each
    thread adds the partner's share of its pairs to its own slice, so the loops need no
    atomics; the pass after the pair loop reduces over threads and zeroes them again."""
    return np.zeros((config.NUMBA_NUM_THREADS, n_fluid, SCATTER_COLUMNS))


def pair_weight_buffer(list_width):
    """Per-thread row (threads, list_width) of one particle's pair values, for
    :func:`summation_density`'s scatter after its gather loop."""
    return np.zeros((config.NUMBA_NUM_THREADS, list_width))


@njit(cache=True, parallel=True, fastmath=PAIR_LOOP_FASTMATH)
def fluid_rates(
    pos, vel, rho, prs, n_targets, mass, h, nu, eta2, body_x, body_y,
    lx, ly, periodic_x, periodic_y, wall_bottom, wall_top,
    continuity, stress, xsph_eps, repulsion, transport_coef, drift_correction, mirror_walls,
    nbr, nbr_count, side, side_image, side_count, scratch,
    acc, drho, xsph,
):
    """Fill acc [m/s^2], drho [kg/(m^3 s)] and xsph [m/s] of the first n_targets particles.

    Each fluid pair is evaluated once (list ``nbr``, partners j > i) and updates both
    particles: every term of a fluid pair is antisymmetric (acceleration, drift) or
    symmetric (density rate) in i and j, so j's share is i's with the sign of the pair
    vectors flipped, added to this thread's slice of ``scratch`` (see
    :func:`scatter_buffer`). The pairs that update i only are in ``side`` (codes in
    ``side_image``): particles from index n_targets on are solid (skeleton) particles,
    whose vel, rho and prs hold the boundary values of :func:`solid_boundary_values`, so
    they enter every sum like fluid neighbours and additionally repel fluid closer than
    the repulsion cutoff; and mirror images across walls, with ghost velocities.

    mass [kg] per particle (uniform), h smoothing length [m], nu kinematic viscosity [m^2/s],
    eta2 viscosity softening [m^2], body force (body_x, body_y) [N/kg]. prs holds, per
    particle, :func:`pressure_terms` from :func:`equation_of_state` (for skeleton
    particles column 4 is 1/rho0^2, see :func:`solid_boundary_values`).

    The optional terms are None when switched off, and Numba compiles one version of this
    loop per combination with the switched-off terms removed (it prunes ``x is None``
    branches on arguments), so a term that is off costs nothing:
      continuity      True: fill drho (continuity density); None: drho untouched
      stress          (eps2, exponent, 1 / W(dp) [m^2]) of the artificial stress; the
                      integer exponent makes f^n a few multiplications, not a pow call
      xsph_eps        XSPH coefficient
      repulsion       (D [m^2/s^2], r0 [m], p1, p2) of the Lennard-Jones repulsion from
                      walls and skeleton particles
      transport_coef  p_b dt / 2 [Pa s] of the transport velocity, whose drift is added to
                      xsph
      drift_correction  True: the momentum equation gets Adami et al. (2013)'s term
                      (1/rho) div(rho v (x) dv) for the particles' drift dv off the
                      material velocity (transport velocity and XSPH: the ``xsph`` the
                      particles moved with this step, read before it is overwritten), as
                      sum_j m (A_i + A_j) / (rho_i rho_j) . grad_i W, A = rho v (x) dv;
                      solid particles do not drift (A_j = 0)
      mirror_walls    (U_bottom, U_top) [m/s]: the side lists hold mirror images with
                      ghost velocities (2 U_wall - u, -v); None in a scene without walls,
                      whose pair loop never reads an image code
    """
    inv_h = 1.0 / h
    norm = norm_2d(h)
    drift_coef = 0.0 if transport_coef is None else transport_coef * mass
    for i in prange(n_targets):
        thread = get_thread_id()
        xi = pos[i, 0]
        yi = pos[i, 1]
        ui = vel[i, 0]
        vi = vel[i, 1]
        rhoi = rho[i]
        pi_rho2 = prs[i, 1]
        ri = prs[i, 2]
        positive_i = prs[i, 0] > 0.0
        inv_rhoi = prs[i, 3]
        inv_rhoi2 = prs[i, 4]
        if drift_correction is not None:
            dvx_i = xsph[i, 0]
            dvy_i = xsph[i, 1]
        ax = 0.0
        ay = 0.0
        rate = 0.0
        sx = 0.0
        sy = 0.0
        for k in range(nbr_count[i]):
            j = nbr[i, k]
            dx = min_image(xi - pos[j, 0], lx, periodic_x)
            dy = min_image(yi - pos[j, 1], ly, periodic_y)
            uij = ui - vel[j, 0]
            vij = vi - vel[j, 1]
            fx, fy, w, gx, gy, _, _ = _pair_force(
                dx, dy, uij, vij, inv_h, norm, mass, nu, eta2, pi_rho2, ri, positive_i,
                inv_rhoi, prs[j, 0], prs[j, 1], prs[j, 2], prs[j, 3], stress)
            if drift_correction is not None:
                # m (A_i + A_j) . grad W / (rho_i rho_j), A . g = rho v (dv . g)
                ci = mass * prs[j, 3] * (dvx_i * gx + dvy_i * gy)
                cj = mass * inv_rhoi * (xsph[j, 0] * gx + xsph[j, 1] * gy)
                fx += ci * ui + cj * vel[j, 0]
                fy += ci * vi + cj * vel[j, 1]
            ax += fx
            ay += fy
            scratch[thread, j, 0] -= fx
            scratch[thread, j, 1] -= fy
            if continuity is not None:
                c = mass * (uij * gx + vij * gy)
                rate += c
                scratch[thread, j, 2] += c
            if xsph_eps is not None or transport_coef is not None:
                dsx = 0.0
                dsy = 0.0
                if xsph_eps is not None:
                    fac = xsph_eps * mass * w / (0.5 * (rhoi + rho[j]))
                    dsx -= fac * uij
                    dsy -= fac * vij
                if transport_coef is not None:
                    fac = drift_coef * (inv_rhoi2 + prs[j, 4])
                    dsx -= fac * gx
                    dsy -= fac * gy
                sx += dsx
                sy += dsy
                scratch[thread, j, 3] -= dsx
                scratch[thread, j, 4] -= dsy
        for k in range(side_count[i]):
            j = side[i, k]
            uj = vel[j, 0]
            vj = vel[j, 1]
            yj = pos[j, 1]
            if mirror_walls is not None:
                image = side_image[i, k]
                yj = image_y(yj, image, ly)
                uj, vj = ghost_velocity(uj, vj, image, mirror_walls[0], mirror_walls[1])
            dx = min_image(xi - pos[j, 0], lx, periodic_x)
            dy = min_image(yi - yj, ly, periodic_y)
            uij = ui - uj
            vij = vi - vj
            fx, fy, w, gx, gy, r, inv_r = _pair_force(
                dx, dy, uij, vij, inv_h, norm, mass, nu, eta2, pi_rho2, ri, positive_i,
                inv_rhoi, prs[j, 0], prs[j, 1], prs[j, 2], prs[j, 3], stress)
            fluid_j = j < n_targets          # a mirror image of a fluid particle
            if drift_correction is not None:
                ci = mass * prs[j, 3] * (dvx_i * gx + dvy_i * gy)
                fx += ci * ui
                fy += ci * vi
                if fluid_j:
                    # the image drifts as its particle, mirrored across the wall
                    cj = mass * inv_rhoi * (xsph[j, 0] * gx - xsph[j, 1] * gy)
                    fx += cj * uj
                    fy += cj * vj
            ax += fx
            ay += fy
            if continuity is not None:
                # skeleton particles do not move: their mirrored velocity is for the
                # viscous (no-slip) term only, the divergence sees the true velocity 0
                if fluid_j:
                    rate += mass * (uij * gx + vij * gy)
                else:
                    rate += mass * (ui * gx + vi * gy)
            if xsph_eps is not None:
                if fluid_j:
                    fac = xsph_eps * mass * w / (0.5 * (rhoi + rho[j]))
                    sx -= fac * uij
                    sy -= fac * vij
            if transport_coef is not None:
                fac = drift_coef * (inv_rhoi2 + prs[j, 4])
                sx -= fac * gx
                sy -= fac * gy
            if repulsion is not None:
                if not fluid_j:
                    f = lennard_jones(r, repulsion[0], repulsion[1], repulsion[2],
                                      repulsion[3]) * inv_r
                    ax += f * dx
                    ay += f * dy
        scratch[thread, i, 0] += ax
        scratch[thread, i, 1] += ay
        scratch[thread, i, 2] += rate
        scratch[thread, i, 3] += sx
        scratch[thread, i, 4] += sy
    for i in prange(n_targets):
        ax = body_x
        ay = body_y
        rate = 0.0
        sx = 0.0
        sy = 0.0
        for thread in range(scratch.shape[0]):
            ax += scratch[thread, i, 0]
            ay += scratch[thread, i, 1]
            rate += scratch[thread, i, 2]
            sx += scratch[thread, i, 3]
            sy += scratch[thread, i, 4]
            for c in range(SCATTER_COLUMNS):
                scratch[thread, i, c] = 0.0
        if repulsion is not None:
            yi = pos[i, 1]
            if wall_bottom:
                ay += lennard_jones(yi, repulsion[0], repulsion[1], repulsion[2], repulsion[3])
            if wall_top:
                ay -= lennard_jones(ly - yi, repulsion[0], repulsion[1], repulsion[2],
                                    repulsion[3])
        acc[i, 0] = ax
        acc[i, 1] = ay
        if continuity is not None:
            drho[i] = rate
        xsph[i, 0] = sx
        xsph[i, 1] = sy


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


@njit(cache=True, parallel=True, fastmath=True)
def _fluid_distances(pos, n_fluid, distance, spacing, min_distance, side_count, out):
    for f in prange(n_fluid):
        if side_count[f] > 0:
            out[f] = max(surface_distance_at(pos[f, 0], pos[f, 1], distance, spacing),
                         min_distance)


@njit(cache=True)
def fluid_surface_distances(pos, n_fluid, surface, side_count):
    """Fill surface[5][f] = max(d(x_f), min_distance) [m], once per step, for the fluid
    particles f < n_fluid that have a solid neighbour in their list (side_count[f] > 0: in a
    periodic cell the side lists hold solid particles only), for the distance-aware no-slip
    (see :func:`solid_boundary_values`), which reads it at the fluid neighbours of solid
    particles only: the rest of the fluid (94% of it in the cylinder cell at 128 across)
    would cost a raster lookup per particle for nothing (0.084 -> 0.010 ms of a 2.9 ms
    step there). Nothing when surface is None
    (Adami's no-slip, or no solid). (The prange loop is a function of its own: inside an
    ``is not None`` branch, Numba 0.68 compiled it to a loop that wrote nothing.)"""
    if surface is not None:
        _fluid_distances(pos, n_fluid, surface[0], surface[1], surface[3], side_count,
                         surface[5])


@njit(cache=True, parallel=True, fastmath=True)
def solid_boundary_values(pos, vel, rho, prs, n_fluid, n_total, h, body_x, body_y,
                          rest_density, p0, gamma, eps1, p_background, lx, ly, periodic_x,
                          periodic_y, nbr, nbr_count, surface):
    """Boundary values of the fixed solid particles n_fluid..n_total-1 (Adami et al. 2012).

    From the fluid neighbours f of solid particle w, with Shepard weights W_wf:
      v~_w = sum v_f W / sum W,         vel_w = 2 v_solid - v~_w = -v~_w (no slip),
      P_w  = (sum P_f W + b . sum rho_f (x_w - x_f) W) / sum W    (hydrostatic correction),
      rho_w from the inverse Tait equation of P_w - P_background, clipped at -0.9 P0 to
      keep rho_w > 0.
    A solid particle with no fluid neighbour gets zero velocity and pressure. Solid particles
    exist only in fully periodic cells, so their lists hold no mirror images.

    surface: None (Adami's -v~_w), or (distance raster [m], its spacing [m], max_ratio,
    min_distance [m], depth of each solid particle [m] (>= 0, fixed), fluid distances [m]
    of this step from :func:`fluid_surface_distances`) for the distance-aware no-slip.
    v~_w is the velocity at the Shepard
    mean position of the fluid neighbours, whose mean distance from the true surface is
    d_f = sum W max(d(x_f), min_distance) / sum W; extrapolating linearly through zero at
    the surface to the solid particle's depth d_w gives
      vel_w = -min(d_w / d_f, max_ratio) v~_w,
    exact for a velocity linear in the wall distance, and so the no-slip sits on the true
    (curved) surface rather than on the lattice staircase. Adami's value is the ratio 1.

    surface[6] True (mode quadratic): the fluid neighbours' velocities are fitted by
    v = a n + c n^2 in their distance n from the surface (kernel-weighted least squares,
    through zero at the surface), and vel_w = -a d_w + c d_w^2: exact for a parabolic
    profile, as in a pressure- or force-driven throat, where the linear extrapolation
    under-drags at second order. Its departure from the linear value is bounded by half
    the linear value (unbounded, the cylinder cell at 128 across stopped on the density
    guard at t = 0.165 s); where the fit is ill-conditioned (the neighbours' distances
    spread over less than ~dx / 4) the linear value is used.
    """
    inv_h = 1.0 / h
    norm = norm_2d(h)
    for w in prange(n_fluid, n_total):
        xw = pos[w, 0]
        yw = pos[w, 1]
        sw = 0.0
        su = 0.0
        sv = 0.0
        sp = 0.0
        sd = 0.0
        s2 = 0.0
        s3 = 0.0
        s4 = 0.0
        su1 = 0.0
        su2 = 0.0
        sv1 = 0.0
        sv2 = 0.0
        for k in range(nbr_count[w]):
            f = nbr[w, k]
            if f >= n_fluid:
                continue
            dx = min_image(xw - pos[f, 0], lx, periodic_x)
            dy = min_image(yw - pos[f, 1], ly, periodic_y)
            wgt, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)  # 0 beyond 3h
            sw += wgt
            su += vel[f, 0] * wgt
            sv += vel[f, 1] * wgt
            sp += (prs[f, 0] + rho[f] * (body_x * dx + body_y * dy)) * wgt
            if surface is not None:
                d = surface[5][f]
                sd += wgt * d
                if surface[6]:
                    wd = wgt * d
                    wd2 = wd * d
                    s2 += wd2
                    s3 += wd2 * d
                    s4 += wd2 * d * d
                    su1 += wd * vel[f, 0]
                    su2 += wd2 * vel[f, 0]
                    sv1 += wd * vel[f, 1]
                    sv2 += wd2 * vel[f, 1]
        if sw > 0.0:
            p = max(sp / sw, p_background - 0.9 * p0)
            ratio = 1.0
            if surface is not None:
                ratio = min(surface[4][w - n_fluid] * sw / sd, surface[2])
            vel[w, 0] = -ratio * su / sw
            vel[w, 1] = -ratio * sv / sw
            if surface is not None and surface[6]:
                det = s2 * s4 - s3 * s3
                # det / s2^2 is the variance of n under the weights W n^2: below
                # min_distance^2 ((dx / 4)^2) the neighbours do not determine a curvature
                if det > surface[3] * surface[3] * s2 * s2:
                    dw = surface[4][w - n_fluid]
                    au = (su1 * s4 - su2 * s3) / det
                    cu = (su2 * s2 - su1 * s3) / det
                    av = (sv1 * s4 - sv2 * s3) / det
                    cv = (sv2 * s2 - sv1 * s3) / det
                    gu = -au * dw + cu * dw * dw
                    gv = -av * dw + cv * dw * dw
                    # the fit's departure from the linear value bounded by half of it
                    lu = vel[w, 0]
                    lv = vel[w, 1]
                    du = gu - lu
                    dv = gv - lv
                    lim = 0.5 * math.sqrt(lu * lu + lv * lv)
                    size = math.sqrt(du * du + dv * dv)
                    if size > lim:
                        du *= lim / size
                        dv *= lim / size
                    vel[w, 0] = lu + du
                    vel[w, 1] = lv + dv
        else:
            p = p_background
            vel[w, 0] = 0.0
            vel[w, 1] = 0.0
        rho[w] = density_from_pressure(p - p_background, rest_density, p0, gamma)
        (prs[w, 0], prs[w, 1], prs[w, 2], prs[w, 3],
         prs[w, 4]) = pressure_terms(rho[w], rest_density, p0, gamma, eps1, p_background)
        # the transport velocity sees skeleton particles where they sit, on the initial
        # lattice at the rest density
        prs[w, 4] = 1.0 / (rest_density * rest_density)


@njit(cache=True, parallel=True, fastmath=True)
def summation_density(pos, rho, prs, n, h, mass, lx, ly, periodic_x, periodic_y, mirror_walls,
                      nbr, nbr_count, side, side_image, side_count, scratch, pair_weights,
                      rest_density, p0, gamma, eps1, p_background):
    """rho_i = sum_j m W_ij [kg/m^3] over all neighbours (fluid, solid and wall images) and
    the particle itself, for the first n particles, and prs[i] = :func:`pressure_terms` of
    the new density (in the pass that reduces the threads' sums: it needs nothing else).

    Each fluid pair once, W added to both (column 0 of ``scratch``, see
    :func:`fluid_rates`). Depends on positions only, so it cannot drift; the skeleton
    particles and the mirror images complete the kernel support at solid surfaces and
    walls. mirror_walls is None in a scene without walls (see :func:`fluid_rates`).

    The partners' shares are scattered after i's list is done, from a per-thread row of
    ``pair_weights`` (threads, list width; :func:`pair_weight_buffer`). With the scatter
    inside the gather loop the pass cost about what the gathers alone and the scatter alone
    cost, one after the other; split, the gather loop has no store but its row and runs
    faster (measured, interleaved: 0.73-0.80x of the pass in the cells at 64 and 128 across
    and the channels at 40 and 80; the densities the same to 5e-16). The same split does not
    pay in :func:`fluid_rates`, whose four scattered sums then go through memory twice.
    """
    inv_h = 1.0 / h
    norm = norm_2d(h)
    self_w = norm * (3.0**5 - 6.0 * 2.0**5 + 15.0)     # W(0)
    for i in prange(n):
        thread = get_thread_id()
        xi = pos[i, 0]
        yi = pos[i, 1]
        total = 0.0
        count = nbr_count[i]
        for k in range(count):
            j = nbr[i, k]
            dx = min_image(xi - pos[j, 0], lx, periodic_x)
            dy = min_image(yi - pos[j, 1], ly, periodic_y)
            w, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)  # 0 beyond 3h
            total += w
            pair_weights[thread, k] = w
        for k in range(count):
            scratch[thread, nbr[i, k], 0] += pair_weights[thread, k]
        for k in range(side_count[i]):
            j = side[i, k]
            yj = pos[j, 1]
            if mirror_walls is not None:
                yj = image_y(yj, side_image[i, k], ly)
            dx = min_image(xi - pos[j, 0], lx, periodic_x)
            dy = min_image(yi - yj, ly, periodic_y)
            w, _ = w_dw_quintic(math.sqrt(dx * dx + dy * dy), inv_h, norm)
            total += w
        scratch[thread, i, 0] += total
    for i in prange(n):
        total = self_w
        for thread in range(scratch.shape[0]):
            total += scratch[thread, i, 0]
            scratch[thread, i, 0] = 0.0
        rho[i] = mass * total
        (prs[i, 0], prs[i, 1], prs[i, 2], prs[i, 3],
         prs[i, 4]) = pressure_terms(rho[i], rest_density, p0, gamma, eps1, p_background)
