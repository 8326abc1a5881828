import math

import numpy as np
import pytest
from scipy.integrate import quad

from sphcore.eos import density_from_pressure, pressure, reference_pressure
from conftest import dw_quintic
from sphcore.kernel import norm_2d, w_dw_quintic, w_quintic
from sphcore.scenes import lattice


@pytest.mark.parametrize("h", [1e-5, 2.75e-5, 1.0])
def test_kernel_integrates_to_one(h):
    total, _ = quad(lambda r: 2 * math.pi * r * w_quintic(r, h), 0, 3 * h, points=[h, 2 * h],
                    epsabs=0, epsrel=1e-12)
    assert total == pytest.approx(1.0, rel=1e-10)


def test_kernel_lattice_sum_close_to_one():
    # sum_j W(r_ij) dx^2 over a square lattice at h = 1.1 dx: the discrete partition of unity
    dx = 1.0
    h = 1.1 * dx
    pts = lattice(21, 21, dx)
    centre = pts[len(pts) // 2]
    r = np.linalg.norm(pts - centre, axis=1)
    assert sum(w_quintic(ri, h) for ri in r) * dx**2 == pytest.approx(1.0, abs=2e-3)


@pytest.mark.parametrize("q", [0.05, 0.5, 0.99, 1.01, 1.5, 1.99, 2.01, 2.5, 2.95])
def test_kernel_gradient_matches_finite_difference(q):
    h = 2.0e-5
    r = q * h
    step = 1e-7 * h
    fd = (w_quintic(r + step, h) - w_quintic(r - step, h)) / (2 * step)
    assert dw_quintic(r, h) == pytest.approx(fd, rel=1e-6)
    w, dw = w_dw_quintic(r, 1.0 / h, norm_2d(h))
    assert w == pytest.approx(w_quintic(r, h), rel=1e-13)
    assert dw == pytest.approx(dw_quintic(r, h), rel=1e-12)


def test_kernel_is_compact_and_continuous():
    h = 1.0
    assert w_quintic(3.0, h) == 0.0 and dw_quintic(3.0, h) == 0.0
    for q in (1.0, 2.0):
        assert w_quintic(q - 1e-12, h) == pytest.approx(w_quintic(q + 1e-12, h), rel=1e-9)
        assert dw_quintic(q - 1e-12, h) == pytest.approx(dw_quintic(q + 1e-12, h), rel=1e-9)


def test_eos_round_trip_and_reference_state():
    rho0, gamma, c = 1000.0, 7.0, 0.05
    p0 = reference_pressure(c, rho0, gamma)
    assert pressure(rho0, rho0, p0, gamma) == 0.0
    for rho in (990.0, 999.9, 1000.1, 1010.0):
        p = pressure(rho, rho0, p0, gamma)
        assert density_from_pressure(p, rho0, p0, gamma) == pytest.approx(rho, rel=1e-13)
    # dP/drho at rho0 is c^2
    eps = 1e-6 * rho0
    slope = (pressure(rho0 + eps, rho0, p0, gamma) - pressure(rho0 - eps, rho0, p0, gamma)) / (2 * eps)
    assert slope == pytest.approx(c**2, rel=1e-8)
