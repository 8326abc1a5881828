"""A job's parameters built from the study configuration (and the job's wildcards): each
rule's ``params:`` call these, so that every rule sees a configuration section the same way
and holds only the keys its job reads (editing another key reruns no job of it)."""

CELL_TIME_AVERAGING = ("average_time", "min_average_time", "average_tolerance")


def cell_geometry(config, cell):
    """The configuration a regular cell's geometry reads, in the configuration's own shape
    (for porescale.config.regular_cell): cells.size [m], cells.<cell> and
    cells.porosity_tolerance."""
    cells = config["cells"]
    return {"cells": {"size": cells["size"], cell: cells[cell],
                      "porosity_tolerance": cells["porosity_tolerance"]}}


def fem_settings(config):
    """The fem section as femref's cell solvers read it (without the square-array sweep)."""
    return {k: v for k, v in config["fem"].items() if k != "square_array"}


def run_control_with(config, overrides):
    """The top-level run_control with a section's overrides (cells.sph, media) applied."""
    return {**config["run_control"], **overrides}


def averaging(section):
    """The time-averaging settings of a section (cells.sph, media) [s, s, -]: the keyword
    arguments of porescale.averaging.porous_flow."""
    return {key: section[key] for key in CELL_TIME_AVERAGING}


def smoothing_check(config):
    """cells.sph.smoothing_check, or the check of no cell."""
    return config["cells"]["sph"].get(
        "smoothing_check", {"cells": [], "resolutions": [], "smoothing_length_ratio": 1.0})
