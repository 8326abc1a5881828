import copy
from pathlib import Path

import pytest
import yaml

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
    # the channels' own sound speed; the cells keep the base one
    assert (channel["equation_of_state"]["density_variation"]
            == config["channel_overrides"]["equation_of_state"]["density_variation"])
    assert (cell["equation_of_state"]["density_variation"]
            == config["sph"]["equation_of_state"]["density_variation"])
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


# --- the schema as the one source of every key's default, unit and description ----------

ROOT = Path(__file__).resolve().parents[1]
# partial overrides of `sph`, one per scheme name: their leaves are those of
# $defs/sph_overrides, whose defaults are the base scheme's (the value a key keeps when an
# override does not set it), so these sections are checked for descriptions, not defaults
OVERRIDE_SECTIONS = ("schemes", "channel_overrides")
# optional keys that config.yaml does not set: unset, they take the value their description
# names, so they have no default of their own
WITHOUT_DEFAULT = {
    "cells.sph.run_control.sample_interval",     # run_control.sample_interval
    "media.run_control.sample_interval",         # run_control.sample_interval
    "stability.measured_region.channel.force_number",    # not recorded
    "stability.measured_region.porous.force_number",     # not recorded
}


NO_DEFAULT = "<no default in the schema>"


def _pointer(schema, ref):
    node = schema
    for part in ref.removeprefix("#/").split("/"):
        node = node[part]
    return node


def _merge(a, b):
    """Two schema nodes that both apply (allOf): properties merged key by key."""
    out = {**a, **{k: v for k, v in b.items() if k not in ("properties", "required")}}
    props = dict(a.get("properties", {}))
    for key, node in b.get("properties", {}).items():
        props[key] = _merge(props[key], node) if key in props else node
    if props:
        out["properties"] = props
    required = list(a.get("required", [])) + list(b.get("required", []))
    if required:
        out["required"] = sorted(set(required))
    return out


def _resolve(schema, node):
    """``node`` with its $ref followed (its siblings kept: they win) and its allOf merged."""
    node = dict(node)
    while "$ref" in node:
        node = {**_pointer(schema, node.pop("$ref")), **node}
    for part in node.pop("allOf", []):
        node = _merge(node, _resolve(schema, part))
    return node


def _children(schema, node):
    """{key: resolved child node} of an object node; a map (``schemes``) has the one child
    ``*``, its additionalProperties."""
    if "properties" in node:
        return {k: _resolve(schema, v) for k, v in node["properties"].items()}
    if isinstance(node.get("additionalProperties"), dict):
        return {"*": _resolve(schema, node["additionalProperties"])}
    return {}


def _leaves(schema, node=None, path=""):
    """(dotted key path, resolved node, required by its parent) of every leaf property."""
    node = _resolve(schema, schema) if node is None else node
    required = set(node.get("required", []))
    for key, child in _children(schema, node).items():
        sub = f"{path}{key}"
        if _children(schema, child):
            yield from _leaves(schema, child, sub + ".")
        else:
            yield sub, child, key in required


def _defaults(schema, node=None, path=""):
    """The schema's defaults as a nested dict (the override sections left out)."""
    node = _resolve(schema, schema) if node is None else node
    out = {}
    for key, child in _children(schema, node).items():
        sub = f"{path}{key}"
        if sub in OVERRIDE_SECTIONS or sub in WITHOUT_DEFAULT:
            continue
        out[key] = (_defaults(schema, child, sub + ".") if "properties" in child
                    else child.get("default", NO_DEFAULT))
    return out


def _study_config():
    with open(ROOT / "config" / "config.yaml") as f:
        return yaml.safe_load(f)


def _differences(expected, actual, path=""):
    """Key paths where two nested dicts differ in a key, a value or a value's type."""
    out = []
    for key in sorted(set(expected) | set(actual)):
        sub = f"{path}{key}"
        if key not in actual:
            out.append(f"{sub}: in config.yaml, no default in the schema")
        elif key not in expected:
            out.append(f"{sub}: default {actual[key]!r} in the schema, not in config.yaml")
        elif isinstance(expected[key], dict) and isinstance(actual[key], dict):
            out.extend(_differences(expected[key], actual[key], sub + "."))
        elif (expected[key] != actual[key] or type(expected[key]) is not type(actual[key])
              or (isinstance(expected[key], list)
                  and [type(v) for v in expected[key]] != [type(v) for v in actual[key]])):
            out.append(f"{sub}: config.yaml {expected[key]!r}, schema default "
                       f"{actual[key]!r}")
    return out


def test_every_leaf_has_a_description_a_unit_and_a_default():
    schema = study_config.load_schema()
    leaves = list(_leaves(schema))
    paths = {p for p, _, _ in leaves}
    # the walk reaches the solver's definitions: sph's leaves are those of sph_overrides
    assert {"sph.time_step.cfl", "fluid.density", "run_control.stop",
            "schemes.*.no_slip.mode", "media.fem.refinement"} <= paths
    problems = []
    for path, node, required in leaves:
        text = node.get("description")
        if not (isinstance(text, str) and text.strip() and "\n" not in text.strip()):
            problems.append(f"{path}: no one-line description ({text!r})")
        unit = node.get("unit")
        if not (isinstance(unit, str) and unit.strip()):
            problems.append(f"{path}: no unit ({unit!r})")
        if path in WITHOUT_DEFAULT:
            if required or "default" in node or "unset:" not in (text or ""):
                problems.append(f"{path}: listed as without default, so must be optional, "
                                f"have none and say in its description what applies unset")
        elif "default" not in node:
            problems.append(f"{path}: no default")
    assert not problems, "schema leaves:\n  " + "\n  ".join(problems)
    assert WITHOUT_DEFAULT <= paths, f"not leaves of the schema: {WITHOUT_DEFAULT - paths}"


def test_every_section_of_the_study_schema_is_described():
    # object properties too (the solver's nested objects excepted: its file describes them
    # by their leaves)
    with open(study_config.SCHEMA_PATH) as f:
        schema = yaml.safe_load(f)
    missing = []

    def walk(node, path):
        for key, child in node.get("properties", {}).items():
            if not str(child.get("description", "")).strip():
                missing.append(f"{path}{key}")
            walk(child, f"{path}{key}.")

    walk(schema, "")
    assert not missing, "no description: " + ", ".join(missing)


def test_schema_defaults_are_the_study_configuration():
    schema = study_config.load_schema()
    cfg = _study_config()
    defaults = _defaults(schema)
    expected = {k: v for k, v in cfg.items() if k not in OVERRIDE_SECTIONS}
    problems = _differences(expected, defaults)
    assert not problems, ("schema defaults and config/config.yaml differ:\n  "
                          + "\n  ".join(problems))
    # every section of the file is covered: each either has defaults or is an override
    assert set(cfg) == set(defaults) | set(OVERRIDE_SECTIONS)
    # the defaults alone make a valid configuration (with the file's named overrides)
    full = dict(copy.deepcopy(defaults), **{k: cfg[k] for k in OVERRIDE_SECTIONS})
    assert study_config.validate(full)


def test_every_key_of_the_study_configuration_has_a_described_property():
    schema = study_config.load_schema()
    problems = []

    def walk(values, node, path):
        children = _children(schema, node)
        for key, value in values.items():
            sub = f"{path}{key}"
            child = children.get(key, children.get("*"))
            if child is None:
                problems.append(f"{sub}: no property in the schema")
            elif isinstance(value, dict):
                walk(value, child, sub + ".")
            elif not str(child.get("description", "")).strip():
                problems.append(f"{sub}: no description in the schema")

    walk(_study_config(), _resolve(schema, schema), "")
    assert not problems, "config/config.yaml keys:\n  " + "\n  ".join(problems)


def test_schema_walk_reports_a_missing_default_by_key_path():
    # the checks above name the key: a default removed, or changed, shows as its path
    schema = study_config.load_schema()
    del schema["properties"]["cells"]["properties"]["lattice_fem"]["properties"][
        "max_size"]["default"]
    cfg = _study_config()
    expected = {k: v for k, v in cfg.items() if k not in OVERRIDE_SECTIONS}
    assert _differences(expected, _defaults(schema)) == [
        f"cells.lattice_fem.max_size: config.yaml 1.33e-05, schema default '{NO_DEFAULT}'"]
    schema = study_config.load_schema()
    schema["properties"]["media"]["properties"]["berea"]["properties"]["voxel_size"][
        "default"] = 5.0e-6
    diff = _differences(expected, _defaults(schema))
    assert diff == ["media.berea.voxel_size: config.yaml 5.345e-06, schema default 5e-06"]


# --- command-line overrides: Snakemake passes a nested --config value as text ------------

def _snakemake_config_value(text):
    """What ``snakemake --config key=TEXT`` puts in the config (its parser, snakemake.cli)."""
    from snakemake.cli import parse_config

    return parse_config([f"key={text}"])["key"]


def test_nested_command_line_values_are_converted_to_the_schema_types(config):
    cfg = copy.deepcopy(config)
    cfg["cells"] = study_config.deep_merge(cfg["cells"],
                                           _snakemake_config_value("{body_force: 0.4}"))
    assert cfg["cells"]["body_force"] == "0.4"            # Snakemake's value: text
    study_config.validate(cfg)
    assert cfg["cells"]["body_force"] == 0.4 and type(cfg["cells"]["body_force"]) is float
    overrides = _snakemake_config_value(
        "{resolution: 20, convergence_resolutions: [16, 32], output_times: [0.01, 1e-1]}")
    cfg["validation"] = study_config.deep_merge(cfg["validation"], overrides)
    cfg["sph"]["xsph"]["enabled"] = "False"               # boolean
    cfg["fem"]["order"] = "1"                             # enum of integers
    cfg["stability"]["sweeps"]["xsph"] = ["0", "1"]       # list of enum values
    cfg["sph"]["equation_of_state"]["sound_speed"] = "0.5"   # number or 'auto'
    cfg["schemes"]["paper"]["viscosity_softening"] = "1.0e-4"  # a named scheme's override
    cfg["fem"]["levels"] = "4.0"                          # an integral number, as an integer
    study_config.validate(cfg)
    assert cfg["validation"]["resolution"] == 20
    assert type(cfg["validation"]["resolution"]) is int
    assert cfg["validation"]["convergence_resolutions"] == [16, 32]
    assert cfg["validation"]["output_times"] == [0.01, 0.1]
    assert cfg["sph"]["xsph"]["enabled"] is False
    assert cfg["fem"]["order"] == 1 and cfg["stability"]["sweeps"]["xsph"] == [0, 1]
    assert cfg["sph"]["equation_of_state"]["sound_speed"] == 0.5
    assert cfg["schemes"]["paper"]["viscosity_softening"] == 1.0e-4
    assert cfg["fem"]["levels"] == 4 and type(cfg["fem"]["levels"]) is int
    # text the schema takes as text stays text
    cfg["sph"]["equation_of_state"]["sound_speed"] = "auto"
    cfg["study_scheme"] = "paper"
    cfg["media"]["random"]["diameter"] = "from_berea"
    study_config.validate(cfg)
    assert cfg["sph"]["equation_of_state"]["sound_speed"] == "auto"
    assert cfg["media"]["random"]["diameter"] == "from_berea"


def test_a_value_that_cannot_be_converted_is_refused_with_key_value_and_type(config):
    msg = _bad(config, lambda c: c["cells"].__setitem__("body_force", "fast"))
    assert "cells.body_force = 'fast'" in msg and "type number" in msg
    msg = _bad(config, lambda c: c["validation"].__setitem__("resolution", "20.5"))
    assert "validation.resolution = '20.5'" in msg and "type integer" in msg
    msg = _bad(config, lambda c: c["sph"]["equation_of_state"].__setitem__("sound_speed",
                                                                           "loud"))
    assert "sph.equation_of_state.sound_speed = 'loud'" in msg
    assert "'auto' or type number" in msg
    msg = _bad(config, lambda c: c["media"].__setitem__("body_forces", ["0.2", "strong"]))
    assert "media.body_forces.1 = 'strong'" in msg and "type number" in msg
    # YAML 1.1's yes / no are not booleans here (as in a YAML 1.2 file)
    msg = _bad(config, lambda c: c["sph"]["xsph"].__setitem__("enabled", "yes"))
    assert "sph.xsph.enabled = 'yes'" in msg and "type boolean" in msg
    # converted, then out of range: the range is named with the converted value
    msg = _bad(config, lambda c: c["cells"].__setitem__("body_force", "-0.4"))
    assert "cells.body_force = -0.4" in msg and "> 0" in msg


def test_snakemake_accepts_a_nested_override_on_the_command_line(tmp_path):
    import subprocess
    import sys

    def dry_run(value):
        return subprocess.run(
            [sys.executable, "-m", "snakemake", "-n", "--cores", "1", "--snakefile",
             str(ROOT / "Snakefile"), "--directory", str(tmp_path), "--config", value,
             "--", "results/cells/square.json"],
            capture_output=True, text=True, timeout=300)

    out = dry_run("cells={body_force: 0.4, sph: {resolution: 32}}")
    assert out.returncode == 0, out.stderr[-3000:]
    out = dry_run("cells={body_force: fast}")
    assert out.returncode != 0
    assert "cells.body_force = 'fast'" in out.stderr + out.stdout
