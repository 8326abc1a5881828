"""The stable region of the SPH scheme, and where the study's default scenes sit in it.

Reads the entries of the stability study (``porescale.stability``), each of which records the
dimensionless numbers of its run, and states the region in those numbers, so that it
applies to scenes at other resolutions and forcings than the ones swept. The region is
measured and applied per scene kind (:data:`KINDS`): solid particles under the surface
no-slip stiffen the explicit viscous coupling (docs/decisions.md, D55, D58), so a channel's
edge says nothing about a porous cell's.
"""

import math

from sphcore import scenes
from sphcore.porous import porous_cell
from sphcore.simulation import Scheme

from . import config as cfgmod
from . import media
from .array_sweep import fem_point, narrowest_gap
from .geometry import cylinder_for_solid_fraction
from .stability import scene_numbers

# the sweep that varies each number (with the automatic step, the sound-speed sweep keeps
# the Courant number fixed, and the time-step sweep keeps the compressibility fixed)
SWEEP_OF_NUMBER = {"courant": "time_step_factor", "fourier": "time_step_factor",
                   "force_number": "time_step_factor", "compressibility": "mach"}


def stable_region(entries, criteria):
    """The measured stable region, per dimensionless number, from stability entries.

    Each number is read off the sweep that varies it (``SWEEP_OF_NUMBER``). A time-step
    sweep multiplies the automatic step, so it scales the criterion that set that step: a
    failed run of it is charged to its binding number, the one largest against its factor
    in ``criteria`` ({"courant": cfl, "fourier": viscous, "force_number": force}, the
    sph.time_step factors). A sound-speed failure is charged to the compressibility.

    Per case: ``first_failure`` is its smallest charged failure, ``stable_up_to`` its
    largest stable value below that (or, with no charged failure, its largest stable
    value, a lower bound only). The region's ``stable_up_to`` is the smallest bound of the
    cases that did fail (they found the edge; a case that never failed was not pushed far
    enough to say more); if none failed, the largest stable value of any case, with
    ``bounded`` False. ``unstable_from`` is the smallest charged failure of any case.
    """
    def binding(e):
        if e["parameter"] != "time_step_factor":
            return "compressibility"
        # a run with implicit viscosity has no Fourier number: it cannot be charged to it
        return max((n for n in criteria if n in e["numbers"]),
                   key=lambda n: e["numbers"][n] / criteria[n])

    region = {}
    for number, parameter in SWEEP_OF_NUMBER.items():
        runs = [e for e in entries if e["parameter"] == parameter and "numbers" in e]
        per_case = {}
        for case in sorted({e["case"] for e in runs}):
            mine = [e for e in runs if e["case"] == case]
            mine = [e for e in mine if number in e["numbers"]]
            fails = [e["numbers"][number] for e in mine
                     if not e["stable"] and binding(e) == number]
            first = min(fails) if fails else None
            below = [e["numbers"][number] for e in mine if e["stable"]
                     and (first is None or e["numbers"][number] < first)]
            per_case[case] = {"stable_up_to": max(below) if below else None,
                              "first_failure": first}
        edges = [c["stable_up_to"] for c in per_case.values()
                 if c["first_failure"] is not None and c["stable_up_to"] is not None]
        tested = [c["stable_up_to"] for c in per_case.values() if c["stable_up_to"] is not None]
        failures = [c["first_failure"] for c in per_case.values()
                    if c["first_failure"] is not None]
        region[number] = {
            "stable_up_to": min(edges) if edges else (max(tested) if tested else None),
            "unstable_from": min(failures) if failures else None,
            "bounded": bool(edges), "per_case": per_case}
    return region


# the scene kinds the region is stated for: channel (walls, no solid particles; measured on
# the Poiseuille channel) and porous (solid particles; measured on the cylinder cell and the
# square-array cell of stability.cylinder.viscous_check)
KINDS = ("channel", "porous")


def scene_kind(scene):
    """The kind of region that applies to ``scene``: porous if it has solid particles."""
    return "porous" if scene.n_solid > 0 else "channel"


def criteria_of_kind(kind, sph):
    """The time-step factors ({"courant": cfl, "fourier": viscous bound, "force_number":
    force}) of the ``sph`` section that set the automatic step of a scene of ``kind``: a
    porous scene under the surface no-slip takes time_step.viscous_solid."""
    ts = sph["time_step"]
    surface = kind == "porous" and sph["no_slip"]["mode"] != "adami"
    return {"courant": ts["cfl"], "fourier": ts["viscous_solid" if surface else "viscous"],
            "force_number": ts["force"]}


def default_margins(numbers, region):
    """{number: stable_up_to / value} of one scene's numbers (> 1: inside, with margin)."""
    return {k: (region[k]["stable_up_to"] / v if v > 0 else math.inf)
            for k, v in numbers.items() if region[k]["stable_up_to"] is not None}




# the margins are ratios of products of floats: a margin equal to the required one may
# come out a rounding error below it
ROUNDING = 1e-9


def check_defaults(config, regions, required_margin, array_fem=None, scenes=None):
    """Every default scene (``scenes``, by default :func:`default_scenes` with the
    square-array sweep's points where the FEM sweep record ``array_fem`` is given) against
    the region of its kind
    (``regions``: {kind: {number: {"stable_up_to": ...}}}, :func:`scene_kind`): its kind,
    numbers, margins (stable_up_to / value), whether it is inside (every margin >= 1) and
    whether it meets ``required_margin``, which applies to the automatic time step and sound
    speed (a fixed step need only be inside)."""
    out = []
    if scenes is None:
        scenes = default_scenes(config, array_fem)
    for label, scene, scheme, sample, automatic in scenes:
        kind = scene_kind(scene)
        region = regions[kind]
        numbers = scene_numbers(scene, scheme, sample)
        margins = default_margins({k: v for k, v in numbers.items() if k in region}, region)
        least = min(margins.values(), default=math.inf)
        required = required_margin if automatic else 1.0
        out.append({"scene": label, "kind": kind, "automatic": automatic,
                    "numbers": numbers, "margins": margins,
                    "inside": least >= 1.0 - ROUNDING,
                    "margin_met": least >= required * (1.0 - ROUNDING)})
    return out


def default_scenes(config, array_fem=None):
    """Every scene the study runs with its default settings, as (label, scene, Scheme,
    sample_interval [s], automatic), automatic meaning the time step and sound speed are the
    solver's own choice: the validation channels with the study and the paper schemes, the
    regular cells at each SPH resolution, the points of the square-array sweep at each of
    its default resolutions and the Berea medium at each body force.

    ``array_fem`` (the FEM sweep record, results/fem/square_array.json, whose Stokes peak
    speed sets each point's sound speed and CFL step as in the study) adds the sweep's
    points; a rung the study refuses (:func:`porescale.array_sweep.narrowest_gap`) is left
    out.

    The random medium is not built here: the numbers of a porous cell depend on its size,
    resolution and body force only (:func:`sphcore.porous.porous_cell`), which it shares
    with the Berea medium.
    """

    fluid = config["fluid"]
    nu = fluid["kinematic_viscosity"]
    study = cfgmod.scheme(config, config["study_scheme"])
    sample = config["run_control"]["sample_interval"]
    out = []
    v = config["validation"]
    # the validation runs the paper's scheme (fixed dt) at its own resolution only
    for name, sph, resolutions in (
            ("study", cfgmod.scheme(config, config["study_scheme"], "channel"),
             sorted(set(v["convergence_resolutions"]) | {v["resolution"]})),
            ("paper", cfgmod.scheme(config, "paper"), [v["resolution"]])):
        scheme = Scheme.from_config(fluid, sph)
        for n in resolutions:
            channel = scenes.poiseuille_channel(n, v["width"], v["poiseuille"]["body_force"], nu)
            out.append((f"poiseuille {n} ({name})", channel, scheme, sample, name == "study"))
            out.append((f"couette {n} ({name})", scenes.couette_channel(
                n, v["width"], v["couette"]["wall_velocity"]), scheme, sample, name == "study"))
    scheme = Scheme.from_config(fluid, study)
    cells = config["cells"]
    cell_sample = cfgmod.deep_merge(config["run_control"],
                                    cells["sph"]["run_control"])["sample_interval"]
    for name in ("square", "cylinder"):
        cell = cfgmod.regular_cell(config, name)
        for n in cells["sph"]["resolutions"]:
            out.append((f"{name} cell {n}", porous_cell(
                cell, n, cells["body_force"], nu, scheme.smoothing_length_ratio), scheme,
                cell_sample, True))
    sweep = cells["square_array_sph"]
    for fraction in (sweep["solid_fractions"] if array_fem is not None else ()):
        cell = cylinder_for_solid_fraction(fraction, cells["size"])
        peak_speed = fem_point(array_fem, fraction)["peak_speed"]
        for n in sweep["resolutions"]:
            if narrowest_gap(cell, n, cells["sph"]["min_throat_spacings"])[1]:
                continue
            out.append((f"square array c = {fraction:g} {n}", porous_cell(
                cell, n, cells["body_force"], nu, scheme.smoothing_length_ratio,
                velocity_scale=peak_speed), scheme, cell_sample, True))
    m = config["media"]
    b = m["berea"]
    berea, _ = media.berea_model(b["image"], b["voxel_size"], b["window_origin"],
                                 m["cell_size"], b["smoothing_sigma"], m["porosity"],
                                 m["resolution"], m["min_throat_spacings"])
    media_sample = cfgmod.deep_merge(config["run_control"],
                                     m["run_control"])["sample_interval"]
    for force in m["body_forces"]:
        out.append((f"media {m['resolution']} b = {force:g}", porous_cell(
            berea, m["resolution"], force, nu, scheme.smoothing_length_ratio), scheme,
            media_sample, True))
    return out
