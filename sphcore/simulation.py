"""Python driver around the Numba time stepper: set-up, chunks, outputs, stop criteria.

No per-particle Python loop runs inside a time step: ``integrator.advance`` runs whole chunks
of steps (one sample interval each) in Numba; between chunks the driver samples the mean
velocity for the steady-state test, stores the requested snapshots and logs progress.
"""

import dataclasses
import logging
import math
import os
import pickle
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import numpy as np

from porescale.geometry import cylinder_cell

from . import integrator, parameters, viscosity
from .boundaries import surface_distances
from .eos import reference_pressure
from .kernel import SUPPORT, w_quintic
from .neighbours import grid_shape
from .porous import porous_cell
from .scenes import poiseuille_channel
from .state import (ArtificialStress, Domain, EquationOfState, Fluid, Guard, ListUpkeep,
                    MirrorWalls, SurfaceNoSlip, Terms, WallRepulsion, allocate_lists,
                    allocate_particles)
from .steady import SteadyDetector
from .timestep import morris_sound_speed, time_step_limits

log = logging.getLogger("sphcore")


class SimulationDiverged(RuntimeError):
    """A guard criterion fired: the run is invalid and must not produce results."""

    def __init__(self, criterion, step, sim_time, detail, remedy, max_density_deviation=None):
        self.criterion, self.step, self.time = criterion, step, sim_time
        self.max_density_deviation = max_density_deviation   # largest |rho/rho0 - 1| seen
        super().__init__(f"SPH run diverged at step {step} (t = {sim_time:.6g} s): "
                         f"{criterion}: {detail}. Likely cause and remedy: {remedy}")


class NotSteady(RuntimeError):
    """A run asked to stop at steady state reached its time limit first."""


_REMEDIES = {
    integrator.STATUS_NONFINITE: (
        "non-finite state", "NaN or Inf in position, velocity or density",
        "the time step is above the stable limit (lower sph.time_step factors or "
        "sph.time_step.fixed) or the sound speed is too low"),
    integrator.STATUS_DENSITY: (
        "density deviation", "|rho/rho0 - 1| exceeded sph.guard.max_density_deviation",
        "the sound speed is too low for this forcing (lower "
        "sph.equation_of_state.density_variation or set a larger sound_speed), or the time "
        "step is too large"),
    integrator.STATUS_LEFT_DOMAIN: (
        "particle left the fluid domain", "a fluid particle crossed a wall",
        "strengthen sph.wall_repulsion (strength, cutoff_ratio) or reduce the time step"),
    integrator.STATUS_MACH: (
        "Mach limit", "a particle speed exceeded sph.guard.max_mach times the sound speed",
        "the flow is faster than the sound speed allows (raise the sound speed, lower the "
        "body force) or the run is blowing up"),
    integrator.STATUS_IN_SOLID: (
        "fluid particle inside a solid", "a fluid particle entered the skeleton",
        "the no-slip boundary leaked: strengthen sph.wall_repulsion, reduce the time step, or "
        "raise the resolution so that every throat is several spacings wide"),
    integrator.STATUS_NEIGHBOUR_OVERFLOW: (
        "particle clumping", "a particle gathered more neighbours than the list holds",
        "tensile instability or collapse: enable sph.artificial_stress or reduce the time step"),
}


_RUN_CONTROL = parameters.defaults("run_control")


@dataclass(slots=True)
class Scheme:
    """Numerical scheme and fluid: the ``fluid`` and ``sph`` config sections as flat fields
    named after their keys (see :mod:`sphcore.parameters`; units as in its schema). No
    defaults here: build one with :meth:`from_config` or :meth:`default`."""

    fluid_density: float                    # rho0 [kg/m^3]
    fluid_kinematic_viscosity: float        # nu [m^2/s]
    smoothing_length_ratio: float           # h / dx
    skin_ratio: float                       # Verlet-list skin / h
    sort_by_cell: bool
    viscosity_softening: float              # eta^2 / h^2
    compiled_terms: str                     # used | all
    density: str                            # continuity | summation
    equation_of_state_gamma: float
    equation_of_state_sound_speed: object   # [m/s], or "auto"
    equation_of_state_density_variation: float
    equation_of_state_background_pressure: float   # [P0]
    artificial_stress: bool
    artificial_stress_eps1: float
    artificial_stress_eps2: float
    artificial_stress_exponent: int
    xsph: bool
    xsph_eps: float
    implicit_viscosity: bool
    implicit_viscosity_sweeps: int
    implicit_viscosity_min_step_ratio: float
    transport_velocity: bool
    transport_velocity_background_pressure: float  # [rho0 c_s^2]
    transport_velocity_courant: float
    wall_repulsion: bool
    wall_repulsion_strength: float          # [V^2]
    wall_repulsion_cutoff_ratio: float      # r0 / dx
    wall_repulsion_p1: float
    wall_repulsion_p2: float
    no_slip_mode: str                       # adami | quadratic
    no_slip_max_ratio: float
    no_slip_min_distance: float             # [dx]
    no_slip_min_spread: float               # [dx]
    time_step_mode: str                     # auto | fixed
    time_step_fixed: float                  # [s]
    time_step_max_factor: float
    time_step_allow_unstable: bool
    time_step_cfl: float
    time_step_viscous: float
    time_step_viscous_solid: float
    time_step_viscous_implicit: float
    time_step_force: float
    guard_check_every: int                  # [steps]
    guard_max_density_deviation: float
    guard_max_mach: float

    def __post_init__(self):
        for name, allowed in parameters.choices().items():
            if getattr(self, name) not in allowed:
                raise ValueError(f"Scheme.{name} = {getattr(self, name)!r} is not allowed; "
                                 f"allowed: {', '.join(map(repr, allowed))}")

    @property
    def rest_density(self):
        """rho0 [kg/m^3]."""
        return self.fluid_density

    @property
    def viscosity(self):
        """Kinematic viscosity nu [m^2/s]."""
        return self.fluid_kinematic_viscosity

    @classmethod
    def from_config(cls, fluid, sph):
        """From complete ``fluid`` and ``sph`` config sections (nested dicts)."""
        fields = parameters.flat_fields(fluid, "fluid_") | parameters.flat_fields(sph)
        names = {f.name for f in dataclasses.fields(cls)}
        unknown, missing = sorted(set(fields) - names), sorted(names - set(fields))
        if unknown or missing:
            raise ValueError(f"Scheme.from_config: keys {unknown} are not allowed and keys "
                             f"{missing} are missing; allowed: the keys of "
                             f"{parameters.SCHEMA_PATH.name}")
        return cls(**fields)

    @classmethod
    def default(cls, **changes):
        """The schema's default scheme, with flat fields changed (e.g. ``xsph=False``)."""
        return cls.from_config(parameters.defaults("fluid"),
                               parameters.defaults("sph")).changed(**changes)

    def changed(self, **changes):
        """A copy with flat fields changed; an unknown field name is refused."""
        names = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(changes) - names)
        if unknown:
            raise ValueError(f"Scheme fields {unknown} are not allowed; allowed: "
                             f"{', '.join(sorted(names))}")
        return dataclasses.replace(self, **changes)


@dataclass(slots=True)
class Control:
    """When to stop and what to record: the ``run_control`` config section (defaults from
    the schema, units as there) and the times [s] of the snapshots to keep."""

    stop: str = _RUN_CONTROL["stop"]                      # steady | time | steps
    end_time: float = _RUN_CONTROL["end_time"]            # [s], stop = time
    steps: int = _RUN_CONTROL["steps"]                    # stop = steps
    max_time: float = _RUN_CONTROL["max_time"]            # [s], a steady run fails after
    sample_interval: float = _RUN_CONTROL["sample_interval"]   # [s]
    steady_tolerance: float = _RUN_CONTROL["steady_tolerance"]
    steady_consecutive: int = _RUN_CONTROL["steady_consecutive"]
    steady_window: int = _RUN_CONTROL["steady_window"]    # samples in the relaxation fit
    progress_interval: float = _RUN_CONTROL["progress_interval"]   # wall seconds
    output_times: tuple = ()                              # [s], multiples of sample_interval

    @classmethod
    def from_config(cls, rc, output_times=()):
        return cls(**rc, output_times=tuple(output_times))


@dataclass
class RunResult:
    """Outcome of a run: snapshots at the requested times and the final state."""

    snapshots: dict                 # time [s] -> {"positions", "velocities", "densities"}
    positions: np.ndarray
    velocities: np.ndarray
    densities: np.ndarray
    time: float
    steps: int
    dt: float
    sound_speed: float
    dt_limits: dict
    steady: bool
    steady_time: float | None
    steady_remaining: float         # estimated remaining relative change at the stop
    wall_s: float
    max_density_deviation: float
    list_rebuilds: int
    implicit_viscosity: bool        # the viscous term taken implicitly (sphcore.viscosity)
    history: dict = field(default_factory=dict)   # "time", "mean_u", "remaining"

    @property
    def particle_steps_per_s(self):
        return self.positions.shape[0] * self.steps / self.wall_s if self.wall_s > 0 else 0.0


def choose_sound_speed(scene, scheme):
    """Configured sound speed, or the Morris criterion for the scene's scales [m/s]."""
    if scheme.equation_of_state_sound_speed != "auto":
        return float(scheme.equation_of_state_sound_speed)
    c = morris_sound_speed(scene.velocity_scale, scene.length_scale, scheme.viscosity,
                           math.hypot(*scene.body_force),
                           scheme.equation_of_state_density_variation)
    if not c > 0.0:
        raise ValueError(
            f"{scene.name}: the Morris criteria give sound speed {c} m/s because the scene has "
            f"no velocity scale and no body force; set sph.equation_of_state.sound_speed")
    return c


def choose_time_step(scene, scheme, sound_speed, sample_interval):
    """(dt [s], limits) with dt dividing the sample interval into whole steps. The explicit
    viscous criterion is ``time_step.viscous_solid`` where solid particles take the no-slip
    extrapolated to the surface: their velocity is up to ``no_slip.max_ratio`` times the
    fluid's beside them, which stiffens the viscous coupling to the wall."""
    h = scheme.smoothing_length_ratio * scene.spacing
    viscous = (scheme.time_step_viscous_solid if has_surface_no_slip(scene, scheme)
               else scheme.time_step_viscous)
    limits = time_step_limits(h, sound_speed, scene.velocity_scale, scheme.viscosity,
                              math.hypot(*scene.body_force), scheme.time_step_cfl,
                              viscous, scheme.time_step_force,
                              scheme.time_step_viscous_implicit
                              if scheme.implicit_viscosity else None)
    binding = binding_limits(scheme, limits)
    if scheme.time_step_mode == "fixed":
        dt = scheme.time_step_fixed
        ratio = sample_interval / dt
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise ValueError(
                f"sph.time_step.fixed = {dt} s does not divide run_control.sample_interval = "
                f"{sample_interval} s into whole steps; choose a divisor")
        auto = min(binding.values())
        if dt > scheme.time_step_max_factor * auto and not scheme.time_step_allow_unstable:
            raise ValueError(
                f"sph.time_step.fixed = {dt:g} s is not allowed for this scene; allowed: up to "
                f"sph.time_step.max_factor = {scheme.time_step_max_factor:g} x the automatic "
                f"step {auto:.4g} s ({min(binding, key=binding.get)}-limited), the measured "
                f"stable region; set sph.time_step.allow_unstable: true to run it anyway")
        if dt > auto:
            log.warning("fixed time step %.4g s is above the Morris limit %.4g s (%s)", dt,
                        auto, min(binding, key=binding.get))
        return dt, limits
    dt = _dividing_step(sample_interval, min(binding.values()))
    if scheme.implicit_viscosity:
        explicit = _dividing_step(sample_interval, min(explicit_limits(limits).values()))
        if dt < scheme.implicit_viscosity_min_step_ratio * explicit:
            return explicit, limits    # the implicit step would not pay for its cost
    return dt, limits


def _dividing_step(sample_interval, limit):
    """The largest step [s] at most ``limit`` [s] that divides the sample interval."""
    return sample_interval / math.ceil(sample_interval / limit - 1e-9)


def explicit_limits(limits):
    """The limits [s] of the explicit step: all but the implicit viscous bound."""
    return {k: v for k, v in limits.items() if k != "viscous_implicit"}


def binding_limits(scheme, limits):
    """The limits [s] the time step must keep: with implicit viscosity its own bound
    (``viscous_implicit``, sphcore.viscosity) stands in for the explicit viscous one."""
    return {k: v for k, v in limits.items()
            if not (scheme.implicit_viscosity and k == "viscous")}


def implicit_viscosity_used(scheme, dt, limits):
    """Whether a run at time step dt [s] with these limits takes the viscous term
    implicitly: the scheme allows it and dt is above the explicit viscous limit. Below it
    the explicit step is stable and cheaper, so a scene whose step another limit sets, or
    whose implicit step would be less than ``implicit_viscosity.min_step_ratio`` times the
    explicit one (:func:`choose_time_step`), runs explicitly."""
    return bool(scheme.implicit_viscosity) and dt > limits["viscous"]


def scheme_terms(scene, scheme, sound_speed, p0, implicit):
    """The :class:`Terms` of a scheme on a scene: each optional term's parameters, None
    where it is off (Numba then compiles the pair loops without it), or with
    ``compiled_terms`` = all its parameters at zero strength; ``implicit`` is the
    run's :class:`sphcore.viscosity.ImplicitViscosity`, active or not.

    The transport velocity's coefficient is (dt_a / 2) p_b with dt_a = C h / (c_s + V) [s]
    and C its own Courant number (``transport_velocity_courant``), not the step the run
    takes: so its strength, and with it the steady state, depends neither on which limit
    sets dt nor on the time step's cfl (docs/decisions.md)."""
    dx = scene.spacing
    h = scheme.smoothing_length_ratio * dx
    v_scale = max(scene.velocity_scale, 1e-30)
    stress = ArtificialStress(float(scheme.artificial_stress_eps2),
                              int(scheme.artificial_stress_exponent),
                              float(1.0 / w_quintic(dx, h)))
    repulsion = WallRepulsion(float(scheme.wall_repulsion_strength * v_scale**2),
                              float(scheme.wall_repulsion_cutoff_ratio * dx),
                              float(scheme.wall_repulsion_p1), float(scheme.wall_repulsion_p2))
    drift_time = scheme.transport_velocity_courant * h / (sound_speed + scene.velocity_scale)
    transport = float(0.5 * drift_time * scheme.transport_velocity_background_pressure
                      * scheme.rest_density * sound_speed**2)
    walls = MirrorWalls(float(scene.u_wall_bottom), float(scene.u_wall_top))
    # a term that is off: compiled out (None), or in at zero strength, whose contributions
    # are exact zeros, so that the results are the same to round-off
    if scheme.compiled_terms == "all":
        off_stress = stress._replace(eps2=0.0)     # and R_i = 0: the EOS's eps1 is 0 when off
        off_xsph, off_transport = 0.0, 0.0
        off_repulsion = repulsion._replace(strength=0.0)
    else:
        off_stress = off_xsph = off_transport = off_repulsion = None
    return Terms(
        continuity=None if scheme.density == "summation" else True,
        artificial_stress=stress if scheme.artificial_stress else off_stress,
        xsph=float(scheme.xsph_eps) if scheme.xsph else off_xsph,
        wall_repulsion=repulsion if scheme.wall_repulsion else off_repulsion,
        transport_velocity=transport if scheme.transport_velocity else off_transport,
        mirror_walls=walls if (scene.wall_bottom or scene.wall_top) else None,
        solid_particles=True if scene.n_solid > 0 else None,
        surface_no_slip=surface_no_slip(scene, scheme),
        implicit_viscosity=implicit)


def has_surface_no_slip(scene, scheme):
    """Whether the scene's solid particles take the no-slip extrapolated to the true
    surface (the quadratic no-slip): it has solid particles and the scheme is not Adami's."""
    return scene.n_solid > 0 and scheme.no_slip_mode != "adami"


def surface_no_slip(scene, scheme):
    """The :class:`SurfaceNoSlip` of a scene with the surface no-slip
    (:func:`has_surface_no_slip`), else None. Solids never move, so their depths are taken
    once."""
    if not has_surface_no_slip(scene, scheme):
        return None
    raster = np.ascontiguousarray(scene.surface_distance, dtype=np.float64)
    spacing = float(scene.surface_spacing)
    solid = np.ascontiguousarray(scene.solid_positions, dtype=np.float64)
    depth = np.maximum(-surface_distances(solid, raster, spacing), 0.0)
    return SurfaceNoSlip(raster, spacing, float(scheme.no_slip_max_ratio),
                         float(scheme.no_slip_min_distance * scene.spacing),
                         float(scheme.no_slip_min_spread * scene.spacing), depth,
                         np.zeros(scene.n_fluid))


def neighbour_lists(scene, list_radius):
    """Empty :class:`NeighbourLists` for a scene: fluid pairs once (about half the
    neighbours) in ``pairs``; solid particles list all their fluid neighbours there, and a
    fluid particle's side list (solid neighbours, mirror images) can hold as many."""
    if scene.n_solid > 0 and (scene.wall_bottom or scene.wall_top):
        raise ValueError(f"{scene.name}: solid particles in a scene with walls are not "
                         f"allowed; allowed: solid particles in a fully periodic cell, or "
                         f"walls without solid particles (the lists hold no mirror images "
                         f"of solid particles)")
    if min(scene.lx, scene.ly) < 2.0 * list_radius:
        raise ValueError(
            f"domain {scene.lx:g} x {scene.ly:g} m is smaller than twice the neighbour "
            f"radius {list_radius:g} m; use a finer resolution")
    ncx, ncy = grid_shape(scene.lx, scene.ly, list_radius)
    width = int(math.ceil(1.6 * math.pi * (list_radius / scene.spacing) ** 2)) + 8
    return allocate_lists(list_radius, ncx, ncy, scene.n_fluid,
                          scene.n_fluid + scene.n_solid, width)


class Solver:
    """A prepared SPH run of one scene: arrays allocated, sound speed and dt chosen.

    Its state is in named containers (:mod:`sphcore.state`): ``particles``, ``fluid``,
    ``eos``, ``domain``, ``lists``, ``terms``, ``guard`` and ``list_upkeep``.
    """

    def __init__(self, scene, scheme, control):
        self.scene, self.scheme, self.control = scene, scheme, control
        self.sound_speed = choose_sound_speed(scene, scheme)
        self.dt, self.dt_limits = choose_time_step(scene, scheme, self.sound_speed,
                                                   control.sample_interval)
        self.steps_per_sample = int(round(control.sample_interval / self.dt))
        dx = scene.spacing
        self.smoothing_length = h = scheme.smoothing_length_ratio * dx
        skin = scheme.skin_ratio * h
        self.lists = neighbour_lists(scene, SUPPORT * h + skin)
        self.list_upkeep = ListUpkeep(skin, float(dx) if scheme.sort_by_cell else 0.0)
        self.n_total = scene.n_fluid + scene.n_solid
        self.particles = allocate_particles(
            np.vstack([scene.positions, scene.solid_positions]),
            np.vstack([scene.velocities, np.zeros_like(scene.solid_positions)]),
            np.full(self.n_total, scheme.rest_density))
        p0 = reference_pressure(self.sound_speed, scheme.rest_density,
                                scheme.equation_of_state_gamma)
        self.fluid = Fluid(float(scheme.rest_density * dx * dx), float(h),
                           float(scheme.viscosity), float(scheme.viscosity_softening * h * h),
                           float(scene.body_force[0]), float(scene.body_force[1]))
        self.eos = EquationOfState(
            float(scheme.rest_density), float(p0), float(scheme.equation_of_state_gamma),
            float(scheme.artificial_stress_eps1 if scheme.artificial_stress else 0.0),
            float(scheme.equation_of_state_background_pressure * p0))
        self.domain = Domain(float(scene.lx), float(scene.ly), bool(scene.periodic_x),
                             bool(scene.periodic_y), bool(scene.wall_bottom),
                             bool(scene.wall_top))
        implicit = viscosity.allocate(
            implicit_viscosity_used(scheme, self.dt, self.dt_limits),
            scheme.implicit_viscosity_sweeps, self.dt, scene.n_fluid, scene.n_solid,
            self.lists.pairs.shape[1])
        self.terms = scheme_terms(scene, scheme, self.sound_speed, p0, implicit)
        self.guard = Guard(int(scheme.guard_check_every),
                           float(scheme.guard_max_density_deviation),
                           float(scheme.guard_max_mach * self.sound_speed),
                           np.ascontiguousarray(scene.solid_raster, dtype=np.bool_),
                           float(scene.raster_spacing))
        self._validate_output_times()

    @property
    def implicit_viscosity(self):
        """Whether this run takes the viscous term implicitly (sphcore.viscosity)."""
        return self.terms.implicit_viscosity.active

    def _validate_output_times(self):
        dt_s = self.control.sample_interval
        for t in self.control.output_times:
            k = t / dt_s
            if t <= 0 or abs(k - round(k)) > 1e-6 * max(k, 1.0):
                raise ValueError(f"output time {t} s must be a positive multiple of "
                                 f"run_control.sample_interval = {dt_s} s")

    def _raise(self, status, step, culprit, largest_dev=None):
        criterion, detail, remedy = _REMEDIES[status]
        if culprit >= 0:
            pos, vel = self.particles.position, self.particles.velocity
            detail += (f" (particle {culprit} at x = ({pos[culprit, 0]:.4g}, "
                       f"{pos[culprit, 1]:.4g}) m, v = ({vel[culprit, 0]:.3g}, "
                       f"{vel[culprit, 1]:.3g}) m/s, rho = "
                       f"{self.particles.density[culprit]:.6g} kg/m^3)")
        raise SimulationDiverged(criterion, step, step * self.dt, detail, remedy, largest_dev)

    def advance(self, steps, start=False):
        """Advance ``steps`` steps in Numba; return the :class:`integrator.Chunk`. start:
        first build the lists and take the rates at the current state (see :meth:`start`)."""
        return integrator.advance(
            steps, self.dt, self.particles, self.scene.n_fluid, self.fluid, self.eos,
            self.domain, self.lists, self.terms, self.guard, self.list_upkeep, bool(start))

    def start(self):
        """Build the Verlet lists and take the rates and the solid particles' boundary values
        at the current state; a clumped state is refused before any step."""
        chunk = self.advance(0, start=True)
        if chunk.status != integrator.STATUS_OK:
            # the pair loops would read past the lists' rows
            self._raise(chunk.status, 0, chunk.culprit)

    def _total_steps(self):
        ctl = self.control
        if ctl.stop == "steps":
            return ctl.steps
        if ctl.stop == "time":
            return int(round(ctl.end_time / self.dt))
        return int(math.ceil(ctl.max_time / self.dt))

    def _log_start(self):
        limits = self.dt_limits
        kept = (binding_limits(self.scheme, limits) if self.implicit_viscosity
                else explicit_limits(limits))
        binding = (min(kept, key=kept.get) if self.scheme.time_step_mode == "auto"
                   else "fixed")
        if self.implicit_viscosity:
            binding += "; viscous term implicit"
        log.info("%s: %d particles, dt = %.4g s (%s-limited; limits %s), c_s = %.4g m/s, "
                 "stop = %s", self.scene.name, self.scene.n_fluid, self.dt, binding,
                 ", ".join(f"{k} {v:.3g}" for k, v in limits.items()), self.sound_speed,
                 self.control.stop)

    def _log_progress(self, step, total_steps, elapsed, detector):
        ctl = self.control
        rate = step / elapsed
        left = total_steps - step
        if ctl.stop == "steady":
            more = detector.time_to_steady() + ctl.steady_consecutive * ctl.sample_interval
            left = min(left, more / self.dt)
        log.info("step %d/%d  t = %.4f s  %.0f steps/s  remaining change %.2e  ETA %.1f s",
                 step, total_steps, step * self.dt, rate, detector.remaining[-1], left / rate)

    def _snapshot(self):
        n = self.scene.n_fluid
        return {"positions": self.particles.position[:n].copy(),
                "velocities": self.particles.velocity[:n].copy(),
                "densities": self.particles.density[:n].copy()}

    def run(self, until=None):
        """Run to the stop criterion; return a :class:`RunResult`. Raises on divergence.

        ``until``, for a run with stop "time" or "steps": a function of the history so far
        (``{"time", "mean_u", "remaining", "steady"}``, one entry per sample; ``steady``: the
        steady test's verdict at that sample) called after each
        sample; the run stops early when it returns True (e.g. once a time average is
        known well enough).
        """
        ctl, n = self.control, self.scene.n_fluid
        if until is not None and ctl.stop == "steady":
            raise ValueError("Solver.run: until is not allowed with stop = 'steady' (the "
                             "steady test decides when that run ends); allowed: stop = "
                             "'time' or 'steps'")
        self.start()
        total_steps = self._total_steps()
        detector = SteadyDetector(ctl.steady_tolerance, ctl.steady_consecutive,
                                  ctl.steady_window)
        out_steps = {int(round(t / self.dt)): t for t in ctl.output_times}
        snapshots, history = {}, {"time": [0.0],
                                  "mean_u": [float(self.particles.velocity[:n, 0].mean())],
                                  "remaining": [math.inf], "steady": [False]}
        tally = {"step": 0, "rebuilds": 0, "largest_dev": 0.0, "steady_time": None}
        start = last_log = time.perf_counter()
        self._log_start()
        while tally["step"] < total_steps:
            chunk = self.advance(min(self.steps_per_sample, total_steps - tally["step"]))
            step = tally["step"] = tally["step"] + chunk.steps
            tally["rebuilds"] += chunk.rebuilds
            tally["largest_dev"] = max(tally["largest_dev"], chunk.max_density_deviation)
            if chunk.status != integrator.STATUS_OK:
                self._raise(chunk.status, step, chunk.culprit, tally["largest_dev"])
            t = step * self.dt
            steady_now = detector.add(chunk.mean_u, t - 0.5 * chunk.steps * self.dt, t)
            history["time"].append(t)
            history["mean_u"].append(chunk.mean_u)
            history["remaining"].append(detector.remaining[-1])
            history["steady"].append(steady_now)
            if step in out_steps:
                snapshots[out_steps[step]] = self._snapshot()
            now = time.perf_counter()
            if now - last_log >= ctl.progress_interval or step >= total_steps:
                self._log_progress(step, total_steps, now - start, detector)
                last_log = now
            if ctl.stop == "steady" and steady_now and step >= max(out_steps, default=0):
                tally["steady_time"] = t
                break
            if until is not None and until(history):
                break
        return self._finish(tally, time.perf_counter() - start, detector, snapshots, history)

    def _finish(self, tally, wall, detector, snapshots, history):
        ctl, n, step = self.control, self.scene.n_fluid, tally["step"]
        steady = tally["steady_time"] is not None
        if ctl.stop == "steady" and not steady:
            raise NotSteady(
                f"{self.scene.name}: not steady after run_control.max_time = {ctl.max_time} s "
                f"({step} steps): estimated remaining relative change "
                f"{detector.remaining[-1]:.3g} > run_control.steady_tolerance = "
                f"{ctl.steady_tolerance}; raise max_time or check the run")
        log.info("%s: %d steps in %.2f s (%.0f steps/s, %.3g particle-steps/s), %d list "
                 "rebuilds, max |rho/rho0 - 1| = %.3g", self.scene.name, step, wall,
                 step / wall, n * step / wall, tally["rebuilds"], tally["largest_dev"])
        final = self._snapshot()
        return RunResult(snapshots=snapshots, positions=final["positions"],
                         velocities=final["velocities"], densities=final["densities"],
                         time=step * self.dt, steps=step, dt=self.dt,
                         sound_speed=self.sound_speed, dt_limits=self.dt_limits,
                         steady=steady, steady_time=tally["steady_time"],
                         steady_remaining=detector.remaining[-1], wall_s=wall,
                         max_density_deviation=tally["largest_dev"],
                         list_rebuilds=tally["rebuilds"],
                         implicit_viscosity=self.implicit_viscosity, history=history)


def run(scene, scheme, control):
    """Prepare and run a scene; see :class:`Solver`."""
    return Solver(scene, scheme, control).run()


def jit_warmup(*schemes, scenes=("channel", "cell")):
    """Compile (or load from cache) every kernel for each given scheme (none given: the
    default :class:`Scheme`) on a tiny scene of each kind in ``scenes`` ("channel": mirror
    walls, no skeleton; "cell": periodic with solid particles); return seconds taken.

    The pair loops are compiled once per combination of switched-on terms and scene kind
    (see ``rates.fluid_rates``; with ``compiled_terms`` = all, once per scene kind), so a
    job passes the scheme and scene kind it runs: then the run's wall time holds no
    compilation.
    """
    makers = {"channel": lambda: poiseuille_channel(12, 1.0e-3, 0.02, 1.0e-6),
              "cell": lambda: porous_cell(cylinder_cell(0.5e-3), 12, 0.2, 1.0e-6, 1.1)}
    unknown = [kind for kind in scenes if kind not in makers]
    if unknown:
        raise ValueError(f"jit_warmup: scene kind {unknown[0]!r} is not allowed; allowed: "
                         f"{', '.join(makers)}")
    start = time.perf_counter()
    control = Control(stop="steps", steps=2, sample_interval=1.0e-3)
    quiet = log.level
    log.setLevel(logging.WARNING)
    try:
        for scheme in schemes or (Scheme.default(),):
            for kind in scenes:
                Solver(makers[kind](), scheme, control).run()
    finally:
        log.setLevel(quiet)
    return time.perf_counter() - start


def _warm_from_stdin():
    """Entry of one :func:`jit_warmup_side_by_side` process: a pickled (Scheme, scene kind)
    on stdin, the seconds taken on stdout."""
    scheme, kind = pickle.load(sys.stdin.buffer)
    print(jit_warmup(scheme, scenes=(kind,)))


def _warm_in_process(scheme, kind):
    command = [sys.executable, "-c", "from sphcore.simulation import _warm_from_stdin; "
               "_warm_from_stdin()"]
    # compiling is single-threaded; the thread count is not part of Numba's cache key
    environment = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    done = subprocess.run(command, input=pickle.dumps((scheme, kind)), capture_output=True,
                          check=False, env=environment)
    messages = done.stderr.decode(errors="replace").strip()
    if done.returncode != 0:
        raise RuntimeError(f"JIT compile of a {kind} variant failed (exit {done.returncode}):"
                           f"\n{messages[-3000:]}")
    if messages:
        log.warning("JIT compile of a %s variant: %s", kind, messages[-3000:])
    return float(done.stdout.split()[-1])


def jit_warmup_side_by_side(variants, processes):
    """Compile ``variants`` (name -> (Scheme, scene kind)) in up to ``processes`` Python
    processes at once, into the shared on-disk cache (safe: see :mod:`sphcore.jitcache`),
    the first given first; return (wall seconds, {name: seconds in its process})."""
    start = time.perf_counter()
    with ThreadPoolExecutor(max_workers=max(1, processes)) as pool:
        futures = {name: pool.submit(_warm_in_process, scheme, kind)
                   for name, (scheme, kind) in variants.items()}
        seconds = {name: future.result() for name, future in futures.items()}
    return time.perf_counter() - start, seconds
