"""The physics terms of the scheme, one small function each, inlined into the pair loops.

The pair loops of ``rates`` evaluate each pair once and call these in turn. Adding a term
means writing its function here, a line in the pair loop, and, if it can be switched off, a
field of ``state.Terms`` (set in ``simulation.scheme_terms``) handed to the pair passes. Every function takes the pair's
kernel values from :func:`sphcore.kernel.pair_kernel` (W [1/m^2], grad_i W [1/m^3]) and the
particles' per-particle terms from :func:`pressure_terms`.

Equations (paper section 1, Morris et al. 1997, unless a docstring names another source):
  d rho_i/dt = sum_j m_j v_ij . grad_i W_ij
  d v_i/dt   = - sum_j m_j (P_i/rho_i^2 + P_j/rho_j^2 + R_ij f_ij^n) grad_i W_ij
               + sum_j m_j (mu_i + mu_j) (x_ij . grad_i W_ij) v_ij / (rho_i rho_j (r_ij^2 + eta^2))
               + b + wall repulsion
  dx_i/dt    = v_i + XSPH drift + transport-velocity drift
"""

from numba import njit

from .eos import pressure


@njit(cache=True, inline="always")
def artificial_stress_coefficient(p, rho, eps1):
    """Monaghan (2000)'s R_i [m^5/(kg s^2)] of one particle: eps1 |P_i| / rho_i^2 for
    negative pressure, 0 otherwise."""
    if p < 0.0:
        return eps1 * (-p) / (rho * rho)
    return 0.0


@njit(cache=True, inline="always")
def pressure_terms(rho, eos):
    """(P [Pa], P/rho^2, R, 1/rho, 1/rho^2) of one particle, for :class:`EquationOfState`
    ``eos``: what its neighbours read in the pair loop (the reciprocals spare the pair loop
    a division per pair and term).

    P includes the background pressure [Pa]: a constant that changes no pressure gradient of
    the continuum but keeps the particle pressures positive, so that neighbours repel
    instead of clumping where the flow lowers the pressure (tensile instability)."""
    p = pressure(rho, eos.rest_density, eos.reference_pressure, eos.gamma) \
        + eos.background_pressure
    inv_rho = 1.0 / rho
    inv_rho2 = inv_rho * inv_rho
    return (p, p * inv_rho2, artificial_stress_coefficient(p, rho, eos.stress_eps1), inv_rho,
            inv_rho2)


@njit(cache=True, inline="always")
def store_pressure_terms(pressure_table, i, rho, eos):
    """Write :func:`pressure_terms` of density rho [kg/m^3] into row i of the table."""
    (pressure_table[i, 0], pressure_table[i, 1], pressure_table[i, 2], pressure_table[i, 3],
     pressure_table[i, 4]) = pressure_terms(rho, eos)


@njit(cache=True, inline="always")
def _int_power(x, n):
    """x^n for a small non-negative integer n, by repeated multiplication."""
    result = 1.0
    for _ in range(n):
        result *= x
    return result


@njit(cache=True, inline="always")
def pressure_coefficient(p_rho2_i, p_rho2_j):
    """P_i/rho_i^2 + P_j/rho_j^2 [m^5/(kg s^2)]: the symmetric pressure gradient's weight
    of -m grad_i W (Monaghan 1992), which conserves momentum pair by pair."""
    return p_rho2_i + p_rho2_j


@njit(cache=True, inline="always")
def artificial_stress(pressure_weight, r_i, r_j, positive_i, p_j, w, stress):
    """R_ij f_ij^n [m^5/(kg s^2)], added to the pressure weight (Monaghan 2000, Gray et al.
    2001): f_ij = W(r_ij) / W(dx), R_ij = R_i + R_j, or eps2 (P_i/rho_i^2 + P_j/rho_j^2)
    where both pressures are positive. ``stress``: :class:`ArtificialStress`."""
    # a select, not a branch: the pressure signs of the pair flip at random where the
    # pressure is near zero, so a branch would be mispredicted
    r_ij = r_i + r_j
    both_positive = positive_i & (p_j > 0.0)
    r_ij = stress.eps2 * pressure_weight if both_positive else r_ij
    return r_ij * _int_power(w * stress.inverse_reference_weight, stress.exponent)


@njit(cache=True, inline="always")
def morris_viscosity(mass, nu, inv_rho_i, inv_rho_j, r, dwdr, r2, eta2):
    """Morris et al. (1997)'s viscous weight [1/s] of v_ij in d v_i/dt:
    m (mu_i + mu_j) r dW/dr / (rho_i rho_j (r^2 + eta^2)), mu = rho nu, so
    (mu_i + mu_j) / (rho_i rho_j) = nu (1/rho_i + 1/rho_j)."""
    return mass * nu * (inv_rho_i + inv_rho_j) * r * dwdr / (r2 + eta2)


@njit(cache=True, inline="always")
def pair_acceleration(viscous_weight, pressure_weight, mass, uij, vij, gx, gy):
    """Acceleration [m/s^2] of pair (i, j) on i: the viscous weight times v_ij minus
    m times the pressure weight times grad_i W. j's share of a fluid pair is minus it."""
    return (viscous_weight * uij - mass * pressure_weight * gx,
            viscous_weight * vij - mass * pressure_weight * gy)


@njit(cache=True, inline="always")
def continuity_rate(mass, uij, vij, gx, gy):
    """m v_ij . grad_i W [kg/(m^3 s)]: pair (i, j)'s share of d rho_i / dt, the same for j."""
    return mass * (uij * gx + vij * gy)


@njit(cache=True, inline="always")
def xsph_weight(eps, mass, w, rho_i, rho_j):
    """XSPH (Monaghan 1989): dimensionless weight of -v_ij in particle i's drift,
    eps m W_ij / rho_bar_ij with rho_bar_ij = (rho_i + rho_j) / 2."""
    return eps * mass * w / (0.5 * (rho_i + rho_j))


@njit(cache=True, inline="always")
def transport_velocity_weight(coefficient, inv_rho2_i, inv_rho2_j):
    """Transport velocity (Adami et al. 2013): weight [m^5 s/kg] of -grad_i W in particle
    i's drift, (dt/2) p_b m (1/rho_i^2 + 1/rho_j^2); ``coefficient`` is (dt/2) p_b m.

    A background pressure p_b that acts on the particle positions only drives particles
    from crowded to sparse places and so keeps the distribution uniform where the flow
    would shear it into clumps and voids, without entering the momentum balance."""
    return coefficient * (inv_rho2_i + inv_rho2_j)
