"""Load and validate the study configuration; build the SPH scheme of a named override.

Every problem is reported with the key path, the offending value and what is allowed, before
any job runs. The schema is ``config.schema.yaml`` beside this module.

Snakemake passes a nested ``--config`` value as text (``--config cells='{body_force: 0.4}'``
gives ``{"body_force": "0.4"}``): :func:`validate` first converts such text to the type the
schema gives the key (:func:`coerce`), then validates.
"""

import copy
import importlib.util
import math
import re
from pathlib import Path

import jsonschema
import yaml

SCHEMA_PATH = Path(__file__).with_name("config.schema.yaml")
# what relative paths of the configuration (images) are relative to
PROJECT_ROOT = Path(__file__).resolve().parent.parent
# the solver's parameters (fluid, sph, run_control) with their defaults, units, descriptions
# (found without importing sphcore, which would load Numba)
SOLVER_SCHEMA_PATH = Path(importlib.util.find_spec("sphcore").origin).with_name(
    "parameters.schema.yaml")
# the run_control keys of the steady test (a run's stop, and a stability run's verdict)
STEADY_KEYS = ("steady_tolerance", "steady_consecutive", "steady_window")
# the optional terms a stability sweep switches on or off (0 off, 1 on)
SWITCHED_TERMS = ("artificial_stress", "xsph", "wall_repulsion", "transport_velocity")


class ConfigError(ValueError):
    """The configuration is invalid; the message lists every problem found."""


def load_schema():
    """The study's JSON schema, with the solver's definitions merged into its $defs."""
    with open(SCHEMA_PATH) as f:
        schema = yaml.safe_load(f)
    with open(SOLVER_SCHEMA_PATH) as f:
        schema["$defs"].update(yaml.safe_load(f)["$defs"])
    return schema


def _allowed(schema):
    """Human-readable summary of what a schema node allows."""
    parts = []
    if "enum" in schema:
        parts.append("one of " + ", ".join(repr(v) for v in schema["enum"]))
    if "const" in schema:
        parts.append(f"{schema['const']!r}")
    if "type" in schema:
        parts.append(f"type {schema['type']}")
    for key, word in (("minimum", ">="), ("exclusiveMinimum", ">"), ("maximum", "<="),
                      ("exclusiveMaximum", "<")):
        if key in schema:
            parts.append(f"{word} {schema[key]}")
    if "minItems" in schema:
        parts.append(f"at least {schema['minItems']} items")
    if "properties" in schema and schema.get("additionalProperties") is False:
        parts.append("keys " + ", ".join(schema["properties"]))
    for key in ("oneOf", "anyOf"):
        if key in schema:
            parts.append(" or ".join(_allowed(s) for s in schema[key]))
    return "; ".join(parts) if parts else "see the schema"


def _describe(error):
    path = ".".join(str(p) for p in error.absolute_path) or "<top level>"
    schema = error.schema
    if error.validator == "additionalProperties":
        allowed = ", ".join(schema.get("properties", {})) or "none"
        return f"{path}: {error.message}; allowed keys: {allowed}"
    if error.validator == "required":
        return f"{path}: {error.message}"
    if error.validator in ("oneOf", "anyOf") or "$ref" in schema:
        schema = error.schema
    return (f"{path} = {error.instance!r} is not allowed ({error.message}); "
            f"allowed: {_allowed(schema)}")


def _leaf_errors(errors):
    """Descend into combinators (allOf/oneOf) so each message points at the real key."""
    out = []
    for e in errors:
        if e.validator == "allOf" and e.context:
            out.extend(_leaf_errors(e.context))
        else:
            out.append(e)
    return out


def _resolve(schema, node):
    """``node`` with its $ref followed (its own keys win) and its allOf parts merged, the
    properties key by key (``sph`` is the overrides' properties plus what it requires)."""
    node = dict(node)
    while "$ref" in node:
        target = schema
        for part in node.pop("$ref").removeprefix("#/").split("/"):
            target = target[part]
        node = {**target, **node}
    for part in node.pop("allOf", []):
        part = _resolve(schema, part)
        props = dict(node.get("properties", {}))
        for key, child in part.get("properties", {}).items():
            props[key] = {"allOf": [props[key], child]} if key in props else child
        node = {**part, **node, **({"properties": props} if props else {})}
    return node


def _json_types(schema, node):
    """The JSON types a schema node allows: its ``type``, the types of its enum and const
    values, and those of its oneOf / anyOf alternatives."""
    node = _resolve(schema, node)
    types = node.get("type", [])
    types = {types} if isinstance(types, str) else set(types)
    values = list(node.get("enum", [])) + ([node["const"]] if "const" in node else [])
    types |= {_json_type(v) for v in values}
    for key in ("oneOf", "anyOf"):
        for alternative in node.get(key, []):
            types |= _json_types(schema, alternative)
    return types


def _json_type(value):
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "boolean"
    if isinstance(value, int):
        return "integer"
    if isinstance(value, float):
        return "number"
    if isinstance(value, str):
        return "string"
    return "array" if isinstance(value, list) else "object"


def _readings(text):
    """What a text can stand for, in order: an integer, a (finite) number, a boolean (true /
    false, YAML 1.2: not yes / no), null (null, ~)."""
    t = text.strip()
    if re.fullmatch(r"[+-]?\d+", t):
        yield int(t)
    try:
        number = float(t)
    except ValueError:
        pass
    else:
        if math.isfinite(number):
            yield number
    if t.lower() in ("true", "false"):
        yield t.lower() == "true"
    if t.lower() in ("null", "~"):
        yield None


def _convert(schema, node, text):
    """``text`` as the schema node wants it: kept if the node takes it as text, else its
    first reading that the node accepts, else its first reading of an allowed type (the
    validation then names the range it misses), else kept (the validation refuses it)."""
    validator = jsonschema.Draft202012Validator({**node, "$defs": schema["$defs"]})
    if validator.is_valid(text):
        return text
    allowed = _json_types(schema, node)
    readings = [int(v) if isinstance(v, float) and v.is_integer() and "integer" in allowed
                and "number" not in allowed else v for v in _readings(text)]
    for value in readings:
        if validator.is_valid(value):
            return value
    for value in readings:
        kind = _json_type(value)
        if kind in allowed or (kind == "integer" and "number" in allowed):
            return value
    return text


def _child(schema, node, key):
    """The schema node of ``key`` inside an object node (None: the key is not allowed)."""
    node = _resolve(schema, node)
    props = node.get("properties", {})
    if key in props:
        return props[key]
    extra = node.get("additionalProperties")
    return extra if isinstance(extra, dict) else None


def coerce(config, schema=None):
    """Convert, in place, every text value of ``config`` whose key the schema gives another
    type (number, integer, boolean, null, or an enum of numbers) to that type, as a YAML
    file would have given it; return ``config``. Snakemake's ``--config`` passes nested
    values as text. A text that cannot be read as the key's type is left for the validation
    to refuse (with the key path, the value and the allowed type)."""
    schema = load_schema() if schema is None else schema

    def walk(value, node):
        if node is None:
            return value
        resolved = _resolve(schema, node)
        if isinstance(value, dict):
            for key in value:
                value[key] = walk(value[key], _child(schema, resolved, key))
        elif isinstance(value, list) and isinstance(resolved.get("items"), dict):
            value[:] = [walk(v, resolved["items"]) for v in value]
        elif isinstance(value, str):
            return _convert(schema, resolved, value)
        return value

    walk(config, schema)
    return config


def validate(config, semantic=True):
    """Convert text values to their keys' types (:func:`coerce`, in place), then raise
    :class:`ConfigError` naming every invalid key, value and allowed range (``semantic``:
    also the checks a schema cannot express, which read every sample's image)."""
    schema = load_schema()
    coerce(config, schema)
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(_leaf_errors(validator.iter_errors(config)),
                    key=lambda e: [str(p) for p in e.absolute_path])
    problems = [_describe(e) for e in errors]
    if not problems and semantic:
        problems = _semantic_problems(config)
    if problems:
        raise ConfigError("invalid configuration:\n  - " + "\n  - ".join(problems))
    return config


def _semantic_problems(config):
    """Checks a JSON schema cannot express."""
    problems = []
    if config["study_scheme"] not in config["schemes"]:
        problems.append(f"study_scheme = {config['study_scheme']!r} is not allowed; allowed: "
                        f"one of the keys of schemes ({', '.join(config['schemes'])})")
    interval = config["run_control"]["sample_interval"]
    for i, t in enumerate(config["validation"]["output_times"]):
        k = t / interval
        if abs(k - round(k)) > 1e-6 * max(k, 1.0):
            problems.append(f"validation.output_times.{i} = {t} is not allowed; allowed: "
                            f"multiples of run_control.sample_interval = {interval}")
    ts = config["sph"]["time_step"]
    k = interval / ts["fixed"]
    if abs(k - round(k)) > 1e-6 * k:
        problems.append(f"sph.time_step.fixed = {ts['fixed']} is not allowed; allowed: a "
                        f"divisor of run_control.sample_interval = {interval}")
    array = config["cells"]["square_array_sph"]
    for c in array["solid_fractions"]:
        if not any(math.isclose(c, f, rel_tol=1e-9)
                   for f in config["fem"]["square_array"]["solid_fractions"]):
            problems.append(f"cells.square_array_sph.solid_fractions: {c} is not allowed; "
                            f"allowed: values of fem.square_array.solid_fractions (the FEM "
                            f"points it is compared with)")
    check = config["stability"]["cylinder"]["viscous_check"]["solid_fraction"]
    if not any(math.isclose(check, f, rel_tol=1e-9)
               for f in config["fem"]["square_array"]["solid_fractions"]):
        problems.append(f"stability.cylinder.viscous_check.solid_fraction = {check} is not "
                        f"allowed; allowed: values of fem.square_array.solid_fractions (the "
                        f"FEM point its runs are measured against)")
    for n in array["resolutions"]:
        if n not in array["sweep_resolutions"]:
            problems.append(f"cells.square_array_sph.resolutions: {n} is not allowed; allowed: "
                            f"values of cells.square_array_sph.sweep_resolutions")
    sq = config["fem"]["square_array"]
    if len(sq["solid_fractions"]) != len(sq["reference_drag"]):
        problems.append(f"fem.square_array.reference_drag has {len(sq['reference_drag'])} "
                        f"values; allowed: one per solid fraction "
                        f"({len(sq['solid_fractions'])})")
    if sq["level"] >= config["fem"]["levels"]:
        problems.append(f"fem.square_array.level = {sq['level']} is not allowed; allowed: "
                        f"< fem.levels = {config['fem']['levels']}")
    size = config["cells"]["size"]
    for name, key in (("square", "side"), ("cylinder", "diameter")):
        if config["cells"][name][key] >= size:
            problems.append(f"cells.{name}.{key} = {config['cells'][name][key]} is not "
                            f"allowed; allowed: < cells.size = {size}")
    cs = config["cells"]["sph"]
    if cs["resolution"] not in cs["resolutions"]:
        problems.append(f"cells.sph.resolution = {cs['resolution']} is not allowed; allowed: "
                        f"one of cells.sph.resolutions {cs['resolutions']}")
    for r in cs["smoothing_check"]["resolutions"]:
        if r not in cs["resolutions"]:
            problems.append(f"cells.sph.smoothing_check.resolutions contains {r}, which is not "
                            f"allowed; allowed: values of cells.sph.resolutions "
                            f"{cs['resolutions']} (the check is set beside those runs)")
    med = config["media"]
    for name, section in (("cells.sph", cs), ("media", med)):
        if section["min_average_time"] > section["average_time"]:
            problems.append(f"{name}.min_average_time = {section['min_average_time']} is not "
                            f"allowed; allowed: <= {name}.average_time = "
                            f"{section['average_time']} (the longest averaging)")
    wanted = [med["resolution"] * 2**k for k in (1, 2)]
    if med["berea"]["fem_rasters"] != wanted:
        problems.append(f"media.berea.fem_rasters = {med['berea']['fem_rasters']} is not "
                        f"allowed; allowed: {wanted} (2 and 4 x media.resolution, the "
                        f"ladder the FEM extrapolates with refinement 2)")
    for r in med["check_resolutions"]:
        if r not in med["berea"]["fem_rasters"]:
            problems.append(f"media.check_resolutions contains {r}, which is not allowed; "
                            f"allowed: values of media.berea.fem_rasters "
                            f"{med['berea']['fem_rasters']} (the Berea rasters that exist)")
    if config.get("samples"):
        from .samples import entry_problems
        problems.extend(entry_problems(config, root=PROJECT_ROOT))
    rep = config["sph"]["wall_repulsion"]
    if rep["p1"] <= rep["p2"]:
        problems.append(f"sph.wall_repulsion.p1 = {rep['p1']} is not allowed; allowed: "
                        f"> p2 = {rep['p2']} (otherwise the force attracts)")
    return problems


def load(path):
    """Read a YAML config file and validate it."""
    path = Path(path)
    if not path.exists():
        raise ConfigError(f"config file {path} does not exist")
    with open(path) as f:
        config = yaml.safe_load(f)
    if not isinstance(config, dict):
        raise ConfigError(f"config file {path} does not hold a mapping")
    return validate(config)


def deep_merge(base, override):
    """Copy of base with the nested mapping override applied on top."""
    out = copy.deepcopy(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def scheme(config, name, scene="cell"):
    """The ``sph`` section with the override ``schemes[name]`` applied; in a channel
    (``scene="channel"``) the study scheme also gets ``channel_overrides``: the terms a
    channel does not need switched off, and the channels' own sound speed. Other schemes
    (the paper's) run as they are."""
    if name not in config["schemes"]:
        raise ConfigError(f"scheme {name!r} is not allowed; allowed: "
                          f"{', '.join(config['schemes'])}")
    if scene not in ("cell", "channel"):
        raise ConfigError(f"scene {scene!r} is not allowed; allowed: cell, channel")
    merged = deep_merge(config["sph"], config["schemes"][name])
    if scene == "channel" and name == config["study_scheme"]:
        merged = deep_merge(merged, config.get("channel_overrides", {}))
    return merged


def with_explicit_viscosity(sph):
    """An ``sph`` section with the viscous term always explicit (``implicit_viscosity``
    off): what the speed benchmark times, so that its steps/s stay comparable from one
    version to the next, and what the stability study's viscous check runs, since the
    scenes that run explicitly rely on the bound it measures."""
    return deep_merge(sph, {"implicit_viscosity": {"enabled": False}})


def scheme_differences(config, name, scene="cell"):
    """{dotted key: value} of what scheme ``name`` (in ``scene``, see :func:`scheme`)
    changes relative to ``sph``."""
    def flatten(d, prefix=""):
        for k, v in d.items():
            if isinstance(v, dict):
                yield from flatten(v, f"{prefix}{k}.")
            else:
                yield f"{prefix}{k}", v
    overrides = config["schemes"][name]
    if scene == "channel" and name == config["study_scheme"]:
        overrides = deep_merge(overrides, config.get("channel_overrides", {}))
    return dict(flatten(overrides))


def regular_cell(config, name):
    """The named regular cell (square or cylinder) as a PeriodicCell, porosity checked."""
    from .geometry import GeometryError, cylinder_cell, square_cell

    cells = config["cells"]
    if name == "square":
        cell = square_cell(cells["square"]["side"], cells["size"])
    elif name == "cylinder":
        cell = cylinder_cell(cells["cylinder"]["diameter"], cells["size"])
    else:
        raise ConfigError(f"cell {name!r} is not allowed; allowed: square, cylinder")
    nominal = cells[name]["porosity"]
    if abs(cell.porosity - nominal) > cells["porosity_tolerance"] * nominal:
        raise GeometryError(
            f"cells.{name}: porosity {cell.porosity:.5f} of the geometry differs from the "
            f"nominal cells.{name}.porosity = {nominal} by more than cells.porosity_tolerance "
            f"= {cells['porosity_tolerance']} (relative)")
    return cell
