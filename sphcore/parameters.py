"""The solver's parameters as the configuration names them: defaults from
``parameters.schema.yaml`` (the one source of them), and the flat field names of
:class:`sphcore.simulation.Scheme`.

A nested configuration key becomes a field by joining its path with ``_``
(``time_step.cfl`` -> ``time_step_cfl``); a section's switch ``enabled`` is named after the
section (``xsph.enabled`` -> ``xsph``); the fluid's keys carry ``fluid_``
(``fluid.density`` -> ``fluid_density``).
"""

from functools import cache
from pathlib import Path

import yaml

SCHEMA_PATH = Path(__file__).with_name("parameters.schema.yaml")


@cache
def schema():
    """The solver's schema definitions: fluid, sph_overrides, sph, run_control."""
    with open(SCHEMA_PATH) as f:
        return yaml.safe_load(f)["$defs"]


def _defaults(properties):
    out = {}
    for key, node in properties.items():
        out[key] = _defaults(node["properties"]) if "properties" in node else node["default"]
    return out


def defaults(section):
    """Nested dict of the defaults of config section ``section`` (fluid, sph, run_control)."""
    name = "sph_overrides" if section == "sph" else section
    return _defaults(schema()[name]["properties"])


def choices():
    """{field name: allowed values} of the parameters that are a choice (schema enums)."""
    out = {}

    def walk(properties, prefix):
        for key, node in properties.items():
            if "properties" in node:
                walk(node["properties"], f"{prefix}{key}_")
            elif "enum" in node:
                out[prefix[:-1] if key == "enabled" else prefix + key] = node["enum"]

    walk(schema()["sph_overrides"]["properties"], "")
    return out


def flat_fields(values, prefix=""):
    """{field name: value} of a nested config section (see the module docstring)."""
    out = {}
    for key, value in values.items():
        if isinstance(value, dict):
            out.update(flat_fields(value, f"{prefix}{key}_"))
        elif key == "enabled":
            out[prefix[:-1]] = value
        else:
            out[prefix + key] = value
    return out
