"""The contract of results/summary.json (../shared/SUMMARY.md) as the tests check it: on
the stored summary of a config/test.yaml run in the fast suite (test_report.py), on a fresh
run with -m slow (test_workflow_e2e.py)."""

import pytest


def assert_summary_contract(s):
    """Every key of the contract that a config/test.yaml run writes, and the relations
    between them (k_rel_diff from the two k, the study's stage times)."""
    for key in ("software", "machine", "validation", "benchmark", "cells", "media"):
        assert key in s
    for name in ("poiseuille", "couette", "poiseuille_paper", "couette_paper"):
        entry = s["validation"][name]
        assert entry["times"] == [0.01, 0.1, "steady"]
        for key in ("resolution", "l2_rel_error", "max_rel_error", "steps", "dt", "sound_speed",
                    "steady_time", "wall_s", "compile_s", "scheme"):
            assert key in entry, (name, key)
    for cell in ("square", "cylinder"):
        fem = s["cells"][cell]["fem"]
        for key in ("dofs", "h_min", "u_superficial", "u_intrinsic", "k_darcy",
                    "k_extrapolated", "k_navier_stokes", "wall_s"):
            assert key in fem, (cell, key)
        c = s["cells"][cell]
        for key in ("resolution", "u_superficial", "u_intrinsic", "k_darcy", "steps",
                    "wall_s"):
            assert key in c["sph"], (cell, key)
        assert c["k_rel_diff"] == pytest.approx(c["sph"]["k_darcy"] / fem["k_darcy"] - 1)
        assert set(c["profile_l2_rel_error"]) == {"mid", "outlet"}
    # SPH on the square-array sweep, against FEM with and without inertia
    sweep = s["cells"]["square_array_sph"]
    assert sweep
    for e in sweep:
        assert {"solid_fraction", "resolution", "k_darcy", "k_rel_diff_stokes",
                "k_rel_diff_navier_stokes"} <= set(e)
        if not e["refused"]:
            # inertia lowers the FEM's k, so SPH lies further above it
            assert e["k_rel_diff_navier_stokes"] >= e["k_rel_diff_stokes"]
    for name, k_paper in (("berea", 2.74e-11), ("random", 4.64e-10)):
        m = s["media"][name]
        assert m["percolates"] and m["k_paper"] == k_paper
        assert len(m["sph"]["u_superficial"]) == len(m["body_forces"]) >= 2
        for key in ("slope", "intercept", "r2", "k_darcy", "k_eq11", "wall_s"):
            assert key in m["sph"], (name, key)
        assert m["k_rel_diff"] == pytest.approx(m["sph"]["k_darcy"] / m["fem"]["k_darcy"] - 1)
        # against FEM with inertia at each force: further above it than above Stokes
        assert len(m["k_rel_diff_navier_stokes"]) == len(m["body_forces"])
        for k, d in zip(m["sph"]["k_per_force"], m["k_rel_diff_navier_stokes"]):
            assert d >= k / m["fem"]["k_darcy"] - 1 - 1e-12
    assert s["media"]["random"]["cylinder_diameter"] > 0
    for name in ("berea", "random"):
        check = s["media"][name]["resolution_check"]
        assert [c["resolution"] for c in check] == [64]
        assert check[0]["k_rel_diff"] == pytest.approx(
            check[0]["k_darcy"] / s["media"][name]["fem"]["k_darcy"] - 1)
    # the user's samples, with the keys ../shared/SUMMARY.md lists
    for name, m in s.get("samples", {}).items():
        assert m["kind"] in ("image", "shapes") and m["flow_direction"] in ("x", "y")
        assert m["percolates"] and 0.0 < m["porosity"] < 1.0
        assert set(m["throat_spacings"]) >= {str(m["sph"]["resolution"])}
        for key in ("resolution", "k_darcy", "r2", "k_per_force", "standard_error", "steps",
                    "wall_s"):
            assert key in m["sph"], (name, key)
        for key in ("dofs", "k_darcy", "k_extrapolated", "extrapolation_error", "wall_s"):
            assert key in m["fem"], (name, key)
        assert isinstance(m["fem"]["asymptotic"], bool)
        assert len(m["sph"]["k_per_force"]) == len(m["body_forces"]) == len(m["reynolds"])
        assert m["k_rel_diff"] == pytest.approx(m["sph"]["k_darcy"] / m["fem"]["k_darcy"] - 1)
        # inertia lowers the FEM's k (at these Reynolds numbers by less than 1%)
        assert all(0.99 < k / m["fem"]["k_darcy"] <= 1.0 for k in m["fem"]["k_navier_stokes"])
    # the stable region and where every default scene sits in it
    region = s["stability_region"]
    # one region per scene kind (D58)
    assert set(region["regions"]) == {"channel", "porous"}
    for kind in region["regions"].values():
        assert set(kind) == {"courant", "fourier", "force_number", "compressibility"}
    labels = [d["scene"] for d in region["defaults"]]
    assert any(lbl.startswith("cylinder cell") for lbl in labels)
    assert any(lbl.startswith("media") for lbl in labels)
    for d in region["defaults"]:
        assert d["kind"] == ("channel" if d["scene"].startswith(("poiseuille", "couette"))
                             else "porous"), d["scene"]
        # a scene that takes the viscous term implicitly has no Fourier bound (D48)
        numbers = set(region["regions"][d["kind"]])
        assert set(d["numbers"]) <= numbers
        assert numbers - set(d["numbers"]) <= {"fourier"}
    # the one JIT compile, apart from the runs; the cells' averaging and its precision
    assert s["sph_jit"]["compile_s"] > 0.0 and set(s["sph_jit"]["per_scheme_s"])
    for cell in ("square", "cylinder"):
        for run in s["cells"][cell]["resolutions"]:
            assert 0.0 < run["average_time"] and run["standard_error"] >= 0.0
    # the stability sweeps, one job each, collected in the configured order
    assert [e["parameter"] for e in s["stability"]][:1] == ["time_step_factor"]
    study = s["study"]
    assert {"commit", "wall_s", "stages"} <= set(study)
    assert study["wall_s"] > 0.0 and study["stages"]
    assert all(seconds >= 0.0 for seconds in study["stages"].values())
