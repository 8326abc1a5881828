"""The measured stable region, and the defaults of every scene inside it."""

import math

import pytest

from porescale.region import (check_defaults, criteria_of_kind, default_scenes, scene_kind,
                              stable_region)
from porescale.stability import stability_numbers


def _entry(case, parameter, stable, **numbers):
    base = {"courant": 0.25, "fourier": 0.1, "force_number": 0.01, "compressibility": 0.01}
    base.update(numbers)
    return {"case": case, "parameter": parameter, "stable": stable, "numbers": base}


def test_stability_numbers_of_a_known_run():
    n = stability_numbers(smoothing_length=2e-5, dt=1e-5, sound_speed=0.1, velocity_scale=0.01,
                          length_scale=1e-3, viscosity=1e-6, body_force=0.2)
    assert n["courant"] == pytest.approx(0.11 * 1e-5 / 2e-5)
    assert n["fourier"] == pytest.approx(1e-6 * 1e-5 / 4e-10)
    assert n["force_number"] == pytest.approx(1e-5 * math.sqrt(0.2 / 2e-5))
    assert n["compressibility"] == pytest.approx(2e-4 / 0.01)     # |b| L dominates


CRITERIA = {"courant": 0.25, "fourier": 0.125, "force_number": 0.25}


def test_stable_region_is_the_edge_of_the_weakest_case_that_failed():
    entries = [
        _entry("a", "time_step_factor", True, courant=0.25),
        _entry("a", "time_step_factor", True, courant=0.5),
        _entry("a", "time_step_factor", False, courant=0.75),
        _entry("b", "time_step_factor", True, courant=0.75),
        # a stable run above a failure does not extend the region of its case
        _entry("b", "time_step_factor", False, courant=1.0),
        _entry("b", "time_step_factor", True, courant=1.5),
        # a case that never failed bounds nothing: it was not pushed to the edge
        _entry("c", "time_step_factor", True, courant=0.1),
        _entry("b", "mach", True, compressibility=0.02),
        _entry("b", "mach", False, compressibility=0.03),
        # a sound-speed failure says nothing about the Courant number
        _entry("a", "mach", False, courant=0.1, compressibility=0.5),
    ]
    region = stable_region(entries, CRITERIA)
    assert region["courant"]["per_case"]["a"] == {"stable_up_to": 0.5, "first_failure": 0.75}
    assert region["courant"]["per_case"]["b"] == {"stable_up_to": 0.75, "first_failure": 1.0}
    assert region["courant"]["stable_up_to"] == 0.5 and region["courant"]["bounded"]
    assert region["courant"]["unstable_from"] == 0.75
    assert region["compressibility"]["stable_up_to"] == 0.02
    assert region["compressibility"]["unstable_from"] == 0.03


def test_a_time_step_failure_is_charged_to_the_criterion_that_set_the_step():
    entries = [
        # viscous-limited (fourier / 0.125 > courant / 0.25): fails on the Fourier number
        _entry("fine", "time_step_factor", True, courant=0.1, fourier=0.25),
        _entry("fine", "time_step_factor", False, courant=0.12, fourier=0.31),
        # Courant-limited: its failure at Fourier 0.2 says nothing about the Fourier number
        _entry("coarse", "time_step_factor", True, courant=0.5, fourier=0.15),
        _entry("coarse", "time_step_factor", False, courant=1.0, fourier=0.2),
    ]
    region = stable_region(entries, CRITERIA)
    assert region["fourier"]["stable_up_to"] == 0.25
    assert region["fourier"]["unstable_from"] == 0.31
    assert region["courant"]["stable_up_to"] == 0.5
    assert region["courant"]["unstable_from"] == 1.0
    # no run failed on the force number: only a lower bound
    assert not region["force_number"]["bounded"]


def test_a_porous_scene_is_charged_and_checked_against_its_own_kind(config):
    from porescale.geometry import cylinder_cell
    from sphcore.porous import porous_cell
    from sphcore.scenes import poiseuille_channel

    cell = porous_cell(cylinder_cell(0.5e-3), 16, 0.2, 1.0e-6, 1.1)
    assert scene_kind(cell) == "porous"
    assert scene_kind(poiseuille_channel(20, 1e-3, 0.02, 1e-6)) == "channel"
    from porescale.config import scheme

    ts = config["sph"]["time_step"]
    study = scheme(config, config["study_scheme"])
    assert study["no_slip"]["mode"] != "adami"
    # the porous scenes' explicit step is set by the stiffer bound (D55): a run at 1.9 x it
    # is charged to the Fourier number, not to the Courant number
    porous = criteria_of_kind("porous", study)
    assert porous["fourier"] == ts["viscous_solid"]
    assert criteria_of_kind("channel", study)["fourier"] == ts["viscous"]
    adami = {**study, "no_slip": {**study["no_slip"], "mode": "adami"}}
    assert criteria_of_kind("porous", adami)["fourier"] == ts["viscous"]
    f = ts["viscous_solid"]
    entries = [_entry("cell", "time_step_factor", True, courant=0.2 * 1.5, fourier=1.5 * f),
               _entry("cell", "time_step_factor", False, courant=0.2 * 1.9, fourier=1.9 * f)]
    region = stable_region(entries, porous)
    assert region["fourier"]["stable_up_to"] == 1.5 * f
    assert region["fourier"]["unstable_from"] == 1.9 * f
    assert region["courant"]["unstable_from"] is None
    # each default scene is checked against the region of its kind only
    wide = {"courant": {"stable_up_to": 10.0}, "fourier": {"stable_up_to": 10.0},
            "compressibility": {"stable_up_to": 10.0}}
    narrow = {k: {"stable_up_to": 1e-6} for k in wide}
    scenes = default_scenes(config)
    for kinds, failing in ((("channel", "porous"), ()), (("porous",), ("channel",)),
                           (("channel",), ("porous",))):
        regions = {k: (wide if k in kinds else narrow) for k in ("channel", "porous")}
        checked = check_defaults(config, regions, 1.5, scenes=scenes)
        assert {d["kind"] for d in checked} == {"channel", "porous"}
        for d in checked:
            assert d["margin_met"] == (d["kind"] not in failing), (d["scene"], kinds)


def test_every_default_scene_is_inside_the_measured_region_with_the_margin(config):
    """The automatic time step and sound speed of every default scene (channels, cells at
    every resolution, the media at every body force) sit inside the region of its kind the
    stability study measured, by stability.required_margin; the paper's fixed step at
    least inside. The square-array sweep's points take the FEM's peak speed as velocity
    scale, which the automatic sound speed and step follow: checked here over peak speeds
    spread across two decades, as the study's sweep spans them."""
    measured = config["stability"]["measured_region"]
    regions = {kind: {k: {"stable_up_to": v} for k, v in numbers.items()}
               for kind, numbers in measured.items()}
    margin = config["stability"]["required_margin"]
    fractions = config["cells"]["square_array_sph"]["solid_fractions"]
    array_fem = {"points": [{"solid_fraction": c,
                             "peak_speed": 1e-2 * 10.0 ** (-2.0 * c / max(fractions))}
                            for c in fractions]}
    checked = check_defaults(config, regions, margin, array_fem)
    labels = [d["scene"] for d in checked]
    assert any("cylinder cell 128" in s for s in labels)
    assert any("media" in s and "0.8" in s for s in labels)
    # every sweep point at every default rung, but the rung the study refuses (c = 0.6 at
    # 32 across: its narrowest gap is below cells.sph.min_throat_spacings)
    assert "square array c = 0.05 32" in labels and "square array c = 0.6 64" in labels
    assert "square array c = 0.6 32" not in labels
    assert any(not d["automatic"] for d in checked)       # the paper's fixed step
    assert any("fourier" not in d["numbers"] for d in checked)   # implicit viscosity
    for d in checked:
        # a scene whose viscous term is implicit has no Fourier bound
        assert set(d["margins"]) == set(measured[d["kind"]]) & set(d["numbers"]), d["scene"]
        least = min(d["margins"], key=d["margins"].get)
        required = margin if d["automatic"] else 1.0
        assert d["margins"][least] >= required, (
            f"{d['scene']}: {least} margin {d['margins'][least]:.2f} below {required}")
        assert d["margin_met"] and d["inside"]


def test_a_stability_run_stops_once_its_verdict_is_known():
    from porescale.stability import verdict_known

    history = {"time": [0.0], "steady": [False]}
    channel, cell = verdict_known(), verdict_known(average_fraction=0.4)
    stops = {}
    for k in range(1, 101):
        history["time"].append(0.01 * k)
        # the run's steady test holds from t = 0.22 s on, except at 0.30 s
        history["steady"].append(k >= 22 and k != 30)
        for name, known in (("channel", channel), ("cell", cell)):
            if name not in stops and known(history):
                stops[name] = history["time"][-1]
    # the channel stops where the test first holds; the cell once its averaged tail (the
    # last 40%) lies after that point, t (1 - 0.4) >= 0.22 s, and only at a steady sample
    assert stops["channel"] == pytest.approx(0.22)
    assert stops["cell"] == pytest.approx(0.37)
    never = verdict_known()
    assert not any(never({"time": [0.01 * k], "steady": [False] * (k + 1)})
                   for k in range(1, 50))
    late = verdict_known(average_fraction=0.4)
    late({"time": [0.2], "steady": [True]})
    assert not late({"time": [0.4], "steady": [False]})      # not steady at that sample
    assert late({"time": [0.41], "steady": [True]})


def test_the_porous_viscous_check_runs_its_cell_explicitly_against_the_navier_stokes_fem(
        config):
    import logging

    from porescale.config import scheme, with_explicit_viscosity
    from porescale.sweeps import porous_viscous_check

    # the FEM sweep's point at this solid fraction, as results/fem/square_array.json has it
    point = {"solid_fraction": 0.1, "k_navier_stokes": 3.94e-8, "reynolds": 5.76,
             "peak_speed": 0.0172, "body_force": config["cells"]["body_force"]}
    # at 64 across the viscous limit sets the automatic step (at 32 the Courant limit does)
    values = {"solid_fraction": 0.1, "resolution": 64, "end_time": 0.002,
              "time_step_factor": [1.0, 1.5]}
    sph = with_explicit_viscosity(scheme(config, config["study_scheme"]))
    record = porous_viscous_check(values, {"error_bound": 0.1}, 0, config["fluid"], sph,
                                  config["cells"]["size"], config["cells"]["body_force"],
                                  {"points": [point]}, logging.getLogger("test"))
    assert record["parameter"] == "viscous_check"
    ts = config["sph"]["time_step"]
    for e, factor in zip(record["entries"], values["time_step_factor"]):
        assert e["case"] == "square_array_c0.1_n64" and "solid fraction 0.1" in e["label"]
        # explicit: the run has a Fourier number, the stiffer bound's times the factor (the
        # automatic dt is rounded down to a whole number of steps per sample)
        bound = factor * ts["viscous_solid"]
        assert 0.99 * bound <= e["numbers"]["fourier"] <= bound
        assert e["parameter"] == "time_step_factor" and e["steps"] > 0
    with pytest.raises(ValueError, match="stability.cylinder.viscous_check.solid_fraction"):
        porous_viscous_check({**values, "solid_fraction": 0.2}, {"error_bound": 0.1}, 0,
                             config["fluid"], sph, config["cells"]["size"],
                             config["cells"]["body_force"], {"points": [point]},
                             logging.getLogger("test"))
