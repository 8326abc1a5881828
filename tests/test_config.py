import copy

import pytest

from porescale import config as study_config


def _bad(config, mutate):
    cfg = copy.deepcopy(config)
    mutate(cfg)
    with pytest.raises(study_config.ConfigError) as err:
        study_config.validate(cfg)
    return str(err.value)


def test_default_config_is_valid(config):
    assert study_config.validate(copy.deepcopy(config))


def test_negative_viscosity_named(config):
    msg = _bad(config, lambda c: c["fluid"].__setitem__("kinematic_viscosity", -1e-6))
    assert "fluid.kinematic_viscosity = -1e-06" in msg and "> 0" in msg


def test_zero_resolution_named(config):
    msg = _bad(config, lambda c: c["validation"].__setitem__("resolution", 0))
    assert "validation.resolution = 0" in msg and ">= 8" in msg


def test_unknown_key_named(config):
    msg = _bad(config, lambda c: c["sph"].__setitem__("smoothing_lenght_ratio", 1.2))
    assert "smoothing_lenght_ratio" in msg and "allowed keys" in msg
    assert "smoothing_length_ratio" in msg


def test_wrong_type_named(config):
    msg = _bad(config, lambda c: c["sph"]["xsph"].__setitem__("enabled", "yes"))
    assert "sph.xsph.enabled = 'yes'" in msg and "boolean" in msg


def test_steady_window_below_the_fit_named(config):
    # the relaxation fit has three parameters: a window of fewer than four samples is refused
    msg = _bad(config, lambda c: c["cells"]["sph"]["run_control"].__setitem__(
        "steady_window", 3))
    assert "cells.sph.run_control.steady_window = 3" in msg and ">= 4" in msg


def test_bad_scheme_override_named(config):
    msg = _bad(config, lambda c: c["schemes"]["paper"].__setitem__("viscosity_softening", 0))
    assert "schemes.paper.viscosity_softening = 0" in msg


def test_enum_named(config):
    msg = _bad(config, lambda c: c["run_control"].__setitem__("stop", "never"))
    assert "run_control.stop = 'never'" in msg and "'steady'" in msg


def test_semantic_checks(config):
    msg = _bad(config, lambda c: c.__setitem__("study_scheme", "nope"))
    assert "study_scheme = 'nope'" in msg
    msg = _bad(config, lambda c: c["validation"].__setitem__("output_times", [0.015]))
    assert "validation.output_times.0 = 0.015" in msg and "sample_interval" in msg
    msg = _bad(config, lambda c: c["media"].__setitem__("check_resolutions", [96]))
    assert "media.check_resolutions contains 96" in msg and "fem_rasters" in msg
    msg = _bad(config, lambda c: c["cells"]["sph"]["smoothing_check"].__setitem__(
        "resolutions", [48]))
    assert "cells.sph.smoothing_check.resolutions contains 48" in msg
    assert "cells.sph.resolutions" in msg
    msg = _bad(config, lambda c: c["media"].__setitem__("min_average_time", 0.5))
    assert "media.min_average_time = 0.5" in msg and "media.average_time = 0.3" in msg


def test_missing_file():
    with pytest.raises(study_config.ConfigError, match="does not exist"):
        study_config.load("/nonexistent/config.yaml")


def test_scheme_merge(config):
    merged = study_config.scheme(config, "paper")
    assert merged["time_step"]["mode"] == "fixed"
    assert merged["time_step"]["cfl"] == config["sph"]["time_step"]["cfl"]
    assert study_config.scheme_differences(config, "paper") == {"time_step.mode": "fixed"}


def test_channel_overrides_apply_to_the_study_scheme_in_channels_only(config):
    study = config["study_scheme"]
    channel = study_config.scheme(config, study, "channel")
    cell = study_config.scheme(config, study)
    for term in ("artificial_stress", "xsph", "wall_repulsion", "transport_velocity"):
        assert channel[term]["enabled"] is False
    # the cells: the transport velocity, and no artificial stress (its drag does not vanish
    # with resolution)
    assert cell["transport_velocity"]["enabled"] and not cell["artificial_stress"]["enabled"]
    # and the no-slip fitted by a parabola in the wall distance (throat profiles)
    assert cell["no_slip"]["mode"] == "quadratic"
    # particles re-sorted by cell where the flow mixes them, not in the channels
    assert cell["sort_by_cell"] and not channel["sort_by_cell"]
    # the paper's scheme runs with its own terms everywhere
    assert study_config.scheme(config, "paper", "channel") == study_config.scheme(config, "paper")
    diff = study_config.scheme_differences(config, study, "channel")
    assert diff["xsph.enabled"] is False and diff["density"] == "summation"
    with pytest.raises(study_config.ConfigError, match="scene 'pipe' is not allowed"):
        study_config.scheme(config, study, "pipe")


def test_json_writer_drops_values_not_computed(tmp_path):
    from porescale import io

    path = tmp_path / "x.json"
    io.write_json(path, {"a": 1.0, "order": float("nan"), "nested": {"b": float("inf"), "c": 2}})
    assert io.read_json(path) == {"a": 1.0, "nested": {"c": 2}}
    with pytest.raises(ValueError, match="not a finite number"):
        io.write_json(path, {"errors": [1.0, float("nan")]})
    assert io.read_json(path) == {"a": 1.0, "nested": {"c": 2}}   # old file untouched
