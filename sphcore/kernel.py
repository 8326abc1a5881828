"""Quintic spline kernel of Morris, Fox & Zhu (1997) in 2D.

W(r, h) = a_d * w(q), q = r / h, support radius 3h, a_d = 7 / (478 pi h^2) [1/m^2].
The functions are scalar ``njit`` functions meant to be inlined into pair loops.
"""

import math

from numba import njit

SUPPORT = 3.0  # kernel support radius in units of h

# fast-math for the pair loops, without reassociation ("reassoc"): the pair sums keep their
# order, so a pass gives the same sums whatever shape its loop has, and LLVM does not
# vectorise the neighbour loop into gathers, measured 2.7x slower (docs/decisions.md)
PAIR_LOOP_FASTMATH = {"nnan", "ninf", "nsz", "arcp", "contract", "afn"}


@njit(cache=True, inline="always")
def norm_2d(h):
    """Normalisation a_d [1/m^2] of the 2D quintic spline with smoothing length h [m]."""
    return 7.0 / (478.0 * math.pi * h * h)


@njit(cache=True, inline="always")
def w_quintic(r, h):
    """Kernel value W(r, h) [1/m^2] for distance r [m] and smoothing length h [m]."""
    q = r / h
    if q >= 3.0:
        return 0.0
    t3 = 3.0 - q
    w = t3 * t3 * t3 * t3 * t3
    if q < 2.0:
        t2 = 2.0 - q
        w -= 6.0 * t2 * t2 * t2 * t2 * t2
        if q < 1.0:
            t1 = 1.0 - q
            w += 15.0 * t1 * t1 * t1 * t1 * t1
    return norm_2d(h) * w


@njit(cache=True, inline="always")
def w_dw_quintic(r, inv_h, norm):
    """(W [1/m^2], dW/dr [1/m^3]) in one pass, sharing the powers of (3-q), (2-q), (1-q).

    Takes 1/h [1/m] and the normalisation a_d = norm_2d(h) [1/m^2], hoisted out of pair loops.
    Branch-free: each piece is max(c - q, 0)^5, zero beyond its range, so the result is
    exactly zero beyond the support. Once a flow has sheared the initial lattice, the
    branches of a piecewise evaluation are taken in a different pattern for every particle
    and mispredicted; computing all three pieces is cheaper.
    """
    q = r * inv_h
    t = max(3.0 - q, 0.0)
    t2 = t * t
    a4 = t2 * t2
    t = max(2.0 - q, 0.0)
    t2 = t * t
    b4 = t2 * t2
    t = max(1.0 - q, 0.0)
    t2 = t * t
    c4 = t2 * t2
    w = a4 * max(3.0 - q, 0.0) - 6.0 * b4 * max(2.0 - q, 0.0) + 15.0 * c4 * t
    d = -5.0 * a4 + 30.0 * b4 - 75.0 * c4
    return norm * w, norm * d * inv_h


@njit(cache=True, inline="always")
def pair_kernel(dx, dy, inv_h, norm):
    """Kernel values of a pair at separation (dx, dy) [m]: (r^2 [m^2], r [m], 1/r [1/m],
    W [1/m^2], dW/dr [1/m^3], grad_i W x and y [1/m^3]).

    No test of the support: the kernel is exactly zero beyond it, and a branch per pair
    would be mispredicted once the lattice is sheared (see :func:`w_dw_quintic`).
    Coincident particles get a zero gradient."""
    r2 = dx * dx + dy * dy
    r = math.sqrt(r2)
    inv_r = 1.0 / max(r, 1e-300)
    w, dwdr = w_dw_quintic(r, inv_h, norm)
    return r2, r, inv_r, w, dwdr, dwdr * inv_r * dx, dwdr * inv_r * dy
