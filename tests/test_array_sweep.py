"""SPH against FEM on the square-array sweep (porescale.array_sweep, femref's sweep with
inertia): the comparison's arithmetic, refused rungs, the FEM's inertial correction, and a
coarse SPH point against it."""

import math

import pytest

from porescale import array_sweep
from porescale.config import ConfigError, scheme as scheme_config, validate
from porescale.geometry import cylinder_for_solid_fraction

FEM = {"points": [
    {"solid_fraction": 0.1, "k_darcy": 4.0e-8, "k_navier_stokes": 3.9e-8,
     "inertia_rel_diff": -0.025, "reynolds": 4.0, "peak_speed": 0.02},
    {"solid_fraction": 0.6, "k_darcy": 5.7e-10, "k_navier_stokes": 5.69e-10,
     "inertia_rel_diff": -0.0018, "reynolds": 0.05, "peak_speed": 1.0e-3}]}


def test_the_comparison_takes_each_difference_against_its_own_fem():
    run = {"solid_fraction": 0.1, "resolution": 32, "porosity": 0.9, "k_darcy": 3.95e-8,
           "standard_error": 1e-3, "steps": 100, "wall_s": 1.0, "narrowest_gap_spacings": 20.0}
    cell = cylinder_for_solid_fraction(0.6, 1e-3)
    refused = array_sweep.refused_record(0.6, 32, cell, 3.0, "narrowest gap 3.00 spacings")
    rows = array_sweep.comparison(FEM, [refused, run])
    assert [(r["solid_fraction"], r["resolution"]) for r in rows] == [(0.1, 32), (0.6, 32)]
    assert rows[0]["k_rel_diff_stokes"] == pytest.approx(3.95 / 4.0 - 1)
    assert rows[0]["k_rel_diff_navier_stokes"] == pytest.approx(3.95 / 3.9 - 1)
    assert rows[1]["refused"] and "k_darcy" not in rows[1]
    entries = array_sweep.summary_entries(rows)
    assert set(array_sweep.SUMMARY_KEYS) <= set(entries[1]) and entries[1]["k_darcy"] is None
    assert cell.porosity == pytest.approx(0.4)


def test_a_point_the_fem_did_not_solve_is_refused():
    with pytest.raises(ValueError, match="0.3 is not allowed; allowed: .*0.1, 0.6"):
        array_sweep.fem_point(FEM, 0.3)


def test_a_sweep_fraction_outside_the_fem_sweep_is_a_config_error(config):
    bad = {**config, "cells": {**config["cells"], "square_array_sph": {
        **config["cells"]["square_array_sph"], "solid_fractions": [0.25]}}}
    with pytest.raises(ConfigError, match="square_array_sph.solid_fractions: 0.25 is not "
                                          "allowed; allowed: values of fem.square_array"):
        validate(bad)


def test_inertia_lowers_the_fem_permeability_of_a_dilute_array(config):
    # Navier-Stokes against Stokes at the cells' body force, on the coarsest level (863
    # DOFs), measured: drag 24.844 against Sangani & Acrivos' 24.83, inertia -2.12% at a pore
    # Reynolds number of 5.75, peak speed 1.92 x u_intrinsic
    from femref.cells import square_array_sweep

    fem = config["fem"]
    row, = square_array_sweep([0.1], fem, config["fluid"], 0, config["cells"]["size"],
                              body_force=config["cells"]["body_force"],
                              navier_stokes=fem["navier_stokes"])
    assert row["drag"] == pytest.approx(24.83, rel=2e-3)      # Sangani & Acrivos
    assert -0.026 < row["inertia_rel_diff"] < -0.016
    u_intrinsic = row["k_darcy"] * row["body_force"] / (1e-6 * 0.9)
    assert 1.5 * u_intrinsic < row["peak_speed"] < 2.5 * u_intrinsic
    assert math.isclose(row["reynolds"], u_intrinsic * row["narrowest_gap"] / 1e-6, rel_tol=1e-6)


def test_the_sph_ladder_extrapolates_only_where_it_is_asymptotic():
    from porescale.ladder import extrapolate

    # f = 1 + 0.08 (32 / n)^2: order 2, limit 1
    ns = [32, 64, 128]
    exact = [1.0 + 0.08 * (32 / n) ** 2 for n in ns]
    fit = extrapolate(ns, exact, [1e-4] * 3)
    assert fit["asymptotic"] and fit["observed_order"] == pytest.approx(2.0)
    # the error estimate: the finest rung's distance to the limit plus its standard error
    assert fit["extrapolated"] == pytest.approx(1.0)
    assert fit["error_estimate"] == pytest.approx(0.005 + 1e-4)
    # the cylinder's -0.26 / +0.19 / -0.25%: the increments change sign
    signs = extrapolate(ns, [0.9974, 1.0019, 0.9975], [2e-4] * 3)
    assert not signs["asymptotic"] and signs["reason"] == "the increments change sign"
    assert signs["error_estimate"] == pytest.approx(0.0044)
    # increments within the noise
    noise = extrapolate(ns, [1.0, 1.0005, 1.0007], [5e-4] * 3)
    assert not noise["asymptotic"] and "noise" in noise["reason"]
    with pytest.raises(ValueError, match="one ratio"):
        extrapolate([32, 64, 100], exact, [1e-4] * 3)


def test_a_coarse_sweep_point_agrees_with_the_fem_with_inertia(config):
    # the fast check of the sweep (results/cells/square_array_sph.json): c = 0.2 at 24
    # across (narrowest gap 12 spacings), the study's run control and averaging, against
    # the coarsest FEM level. Measured: k_SPH / k_FEM - 1 = -0.12% against the FEM with
    # inertia, -0.59% against Stokes (inertia -0.47%), standard error 0.20%. The bound leaves
    # room for the ~1% run-to-run spread of a coarse run (the steady stop moves with noise)
    import logging

    from femref.cells import square_array_sweep
    from porescale import params
    from porescale.averaging import run_cell

    fem = config["fem"]
    row, = square_array_sweep([0.2], fem, config["fluid"], 0, config["cells"]["size"],
                              body_force=config["cells"]["body_force"],
                              navier_stokes=fem["navier_stokes"])
    cells = config["cells"]
    record = run_cell(cylinder_for_solid_fraction(0.2, cells["size"]), 24, config["fluid"],
                      scheme_config(config, config["study_scheme"]), cells["body_force"],
                      params.run_control_with(config, cells["sph"]["run_control"]),
                      params.averaging(cells["sph"]), 51, cells["sph"]["profile_snapshots"],
                      logging.getLogger("test"), velocity_scale=row["peak_speed"])[0]
    fem_record = {"points": [row]}
    sph = {**record, "solid_fraction": 0.2, "resolution": 24}
    compared, = array_sweep.comparison(fem_record, [sph])
    assert abs(compared["k_rel_diff_navier_stokes"]) < 0.012
    assert -0.007 < compared["inertia_rel_diff"] < -0.003
    assert compared["standard_error"] < 0.005
