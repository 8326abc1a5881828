"""Python driver around the Numba time stepper: set-up, chunks, outputs, stop criteria.

No per-particle Python loop runs inside a time step: ``integrator.advance`` runs whole chunks
of steps (one sample interval each) in Numba; between chunks the driver samples the mean
velocity for the steady-state test, stores the requested snapshots and logs progress.
"""

import logging
import math
import time
from dataclasses import dataclass, field

import numpy as np

from . import integrator, physics
from .eos import reference_pressure
from .kernel import SUPPORT, w_quintic
from .neighbours import grid_shape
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


@dataclass
class Scheme:
    """Numerical scheme and fluid, built from the ``fluid`` and ``sph`` config sections."""

    rest_density: float
    viscosity: float
    smoothing_length_ratio: float = 1.1
    skin_ratio: float = 0.2
    sort_by_cell: bool = False          # fluid particles back in lattice order at rebuilds
    viscosity_softening: float = 0.01
    gamma: float = 7.0
    sound_speed: float | None = None
    density_variation: float = 0.01
    background_pressure: float = 0.0    # in units of P0
    density: str = "continuity"         # continuity | summation
    artificial_stress: bool = True
    eps1: float = 0.2
    eps2: float = 0.05
    stress_exponent: int = 3
    xsph: bool = True
    xsph_eps: float = 0.3
    transport_velocity: bool = False
    transport_pressure: float = 1.0     # p_b in units of rho0 c_s^2
    drift_correction: bool = False      # momentum follows the transport drift (physics)
    wall_repulsion: bool = True
    repulsion_strength: float = 1.0
    repulsion_cutoff_ratio: float = 0.5
    repulsion_p1: float = 12.0
    repulsion_p2: float = 4.0
    no_slip: str = "adami"              # adami | distance | quadratic (see physics)
    no_slip_max_ratio: float = 6.0
    no_slip_min_distance: float = 0.25  # in units of dx
    time_step_mode: str = "auto"
    fixed_time_step: float = 1.0e-4
    max_time_step_factor: float = 2.0   # fixed dt allowed up to this x the automatic dt
    allow_unstable: bool = False        # run a fixed dt beyond that anyway
    cfl: float = 0.25
    viscous_factor: float = 0.125
    force_factor: float = 0.25
    check_every: int = 10
    max_density_deviation: float = 0.05
    max_mach: float = 0.5

    @classmethod
    def from_config(cls, fluid, sph):
        eos, stress = sph["equation_of_state"], sph["artificial_stress"]
        rep, ts, guard = sph["wall_repulsion"], sph["time_step"], sph["guard"]
        c = eos["sound_speed"]
        return cls(
            rest_density=fluid["density"], viscosity=fluid["kinematic_viscosity"],
            smoothing_length_ratio=sph["smoothing_length_ratio"], skin_ratio=sph["skin_ratio"],
            sort_by_cell=sph["sort_by_cell"],
            viscosity_softening=sph["viscosity_softening"], gamma=eos["gamma"],
            sound_speed=None if c == "auto" else float(c),
            density_variation=eos["density_variation"],
            background_pressure=eos["background_pressure"],
            density=sph["density"],
            artificial_stress=stress["enabled"], eps1=stress["eps1"], eps2=stress["eps2"],
            stress_exponent=stress["exponent"],
            xsph=sph["xsph"]["enabled"], xsph_eps=sph["xsph"]["eps"],
            transport_velocity=sph["transport_velocity"]["enabled"],
            transport_pressure=sph["transport_velocity"]["background_pressure"],
            drift_correction=sph["transport_velocity"]["drift_correction"],
            wall_repulsion=rep["enabled"], repulsion_strength=rep["strength"],
            repulsion_cutoff_ratio=rep["cutoff_ratio"], repulsion_p1=rep["p1"],
            repulsion_p2=rep["p2"],
            no_slip=sph["no_slip"]["mode"], no_slip_max_ratio=sph["no_slip"]["max_ratio"],
            no_slip_min_distance=sph["no_slip"]["min_distance"],
            time_step_mode=ts["mode"], fixed_time_step=ts["fixed"],
            max_time_step_factor=ts["max_factor"], allow_unstable=ts["allow_unstable"],
            cfl=ts["cfl"],
            viscous_factor=ts["viscous"], force_factor=ts["force"],
            check_every=guard["check_every"],
            max_density_deviation=guard["max_density_deviation"], max_mach=guard["max_mach"],
        )


@dataclass
class Control:
    """When to stop and what to record (config ``run_control``)."""

    stop: str = "steady"            # steady | time | steps
    end_time: float = 1.0           # [s], stop = time
    steps: int = 6000               # stop = steps
    max_time: float = 5.0           # [s], a steady run not steady by then fails
    sample_interval: float = 0.01   # [s] between mean-velocity samples
    steady_tolerance: float = 1.0e-4
    steady_consecutive: int = 3
    steady_window: int = 20         # samples in the relaxation fit
    output_times: tuple = ()        # [s], multiples of sample_interval
    progress_interval: float = 2.0  # wall seconds between progress lines

    @classmethod
    def from_config(cls, rc, output_times=()):
        return cls(stop=rc["stop"], end_time=rc["end_time"], steps=rc["steps"],
                   max_time=rc["max_time"], sample_interval=rc["sample_interval"],
                   steady_tolerance=rc["steady_tolerance"],
                   steady_consecutive=rc["steady_consecutive"],
                   steady_window=rc["steady_window"],
                   output_times=tuple(output_times),
                   progress_interval=rc["progress_interval"])


def fit_relaxation(times, values, t_now):
    """Least-squares fit of u(t) = u_inf - A exp(-lam (t - t_now)) to samples.

    Variable projection: for a given decay rate lam the model is linear in (u_inf, A), so the
    residual is minimised over lam alone, on a log grid refined around its best point.
    lam is searched between 0.3 / (window span) (slower: indistinguishable from a drift) and
    3 / (sample spacing). Returns (u_inf, A, lam, residual rms); A is the distance of the
    fitted curve from its limit at t_now.
    """
    t = np.asarray(times, dtype=float) - t_now
    u = np.asarray(values, dtype=float)
    span = t[-1] - t[0]
    spacing = span / (len(t) - 1)
    lo, hi = math.log(0.3 / span), math.log(3.0 / spacing)

    def solve(log_rates):
        e = np.exp(-np.exp(log_rates)[:, None] * t[None, :])     # (G, M)
        n = t.size
        se, see = e.sum(axis=1), (e * e).sum(axis=1)
        su, seu = u.sum(), (e * u).sum(axis=1)
        det = n * see - se * se
        det = np.where(det == 0.0, np.finfo(float).tiny, det)
        u_inf = (see * su - se * seu) / det
        amp = (se * su - n * seu) / det        # model u = u_inf - amp * e
        resid = u[None, :] - (u_inf[:, None] - amp[:, None] * e)
        return (resid * resid).sum(axis=1), u_inf, amp

    grid = np.linspace(lo, hi, 41)
    for _ in range(5):
        sse, u_inf, amp = solve(grid)
        k = int(np.argmin(sse))
        step = grid[1] - grid[0]
        best = grid[k]
        grid = np.linspace(max(best - step, lo), min(best + step, hi), 21)
    return float(u_inf[k]), float(amp[k]), math.exp(best), math.sqrt(sse[k] / t.size)


class SteadyDetector:
    """Steady-state test on the mean velocity, averaged over each sample interval.

    Near steady state a diffusive flow relaxes exponentially, u(t) = u_inf - A exp(-lam t)
    with lam set by its slowest mode. Over the last ``window`` samples this model is fitted
    by least squares (:func:`fit_relaxation`), and |A| / |u_inf| is the estimated remaining
    relative change. The run is steady when that estimate is below the tolerance for
    ``consecutive`` samples in a row. A fit over many samples, of interval averages,
    is insensitive to the acoustic noise of a weakly compressible fluid, which makes
    increment ratios of successive samples useless below ~1e-4 (measured on the 40 x 40
    Poiseuille channel: the fitted lam is 9.86 /s against the exact pi^2 nu / L^2 = 9.87 /s,
    and the estimate follows the series solution's remaining change down to ~5e-5).
    A drift slower than the window resolves fits with a large A, so it is never steady, and
    the estimate is never below the rms scatter of the samples about the fit, so a noisy
    signal (e.g. disordered particles in a porous cell) cannot pass for a steady one.
    """

    # the fit has three parameters (u_inf, A, lam): fewer samples than this leave none over
    MIN_WINDOW = 4

    def __init__(self, tolerance, consecutive, window=20):
        if int(window) != window or window < self.MIN_WINDOW:
            raise ValueError(f"run_control.steady_window = {window} is not allowed; allowed: an "
                             f"integer >= {self.MIN_WINDOW} (samples in the relaxation fit)")
        self.tolerance, self.consecutive, self.window = tolerance, consecutive, int(window)
        self.times, self.samples, self.remaining = [], [], []
        self.rate = math.nan
        self._streak = 0

    def add(self, value, sample_time, t_now):
        """Add an interval average at its mid-time; return True once steady at t_now."""
        self.times.append(sample_time)
        self.samples.append(value)
        remaining = math.inf
        if len(self.samples) >= self.window:
            u_inf, amp, self.rate, rms = fit_relaxation(self.times[-self.window:],
                                                         self.samples[-self.window:], t_now)
            # a noisy signal is never steadier than its own scatter about the fit
            if u_inf != 0.0:
                remaining = max(abs(amp), rms) / abs(u_inf)
            elif amp == 0.0 and rms == 0.0:
                remaining = 0.0
        self.remaining.append(remaining)
        self._streak = self._streak + 1 if remaining < self.tolerance else 0
        return self._streak >= self.consecutive

    def time_to_steady(self):
        """Simulated time [s] still needed if the relaxation continues (inf if unknown)."""
        rem = self.remaining[-1] if self.remaining else math.inf
        if not (math.isfinite(rem) and self.rate > 0.0):
            return math.inf
        return math.log(rem / self.tolerance) / self.rate if rem > self.tolerance else 0.0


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
    history: dict = field(default_factory=dict)   # "time", "mean_u", "remaining"

    @property
    def particle_steps_per_s(self):
        return self.positions.shape[0] * self.steps / self.wall_s if self.wall_s > 0 else 0.0


def choose_sound_speed(scene, scheme):
    """Configured sound speed, or the Morris criterion for the scene's scales [m/s]."""
    if scheme.sound_speed is not None:
        return scheme.sound_speed
    c = morris_sound_speed(scene.velocity_scale, scene.length_scale, scheme.viscosity,
                           math.hypot(*scene.body_force), scheme.density_variation)
    if not c > 0.0:
        raise ValueError(
            f"{scene.name}: the Morris criteria give sound speed {c} m/s because the scene has "
            f"no velocity scale and no body force; set sph.equation_of_state.sound_speed")
    return c


def choose_time_step(scene, scheme, sound_speed, sample_interval):
    """(dt [s], limits) with dt dividing the sample interval into whole steps."""
    h = scheme.smoothing_length_ratio * scene.spacing
    limits = time_step_limits(h, sound_speed, scene.velocity_scale, scheme.viscosity,
                              math.hypot(*scene.body_force), scheme.cfl,
                              scheme.viscous_factor, scheme.force_factor)
    if scheme.time_step_mode == "fixed":
        dt = scheme.fixed_time_step
        ratio = sample_interval / dt
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise ValueError(
                f"sph.time_step.fixed = {dt} s does not divide run_control.sample_interval = "
                f"{sample_interval} s into whole steps; choose a divisor")
        auto = min(limits.values())
        if dt > scheme.max_time_step_factor * auto and not scheme.allow_unstable:
            raise ValueError(
                f"sph.time_step.fixed = {dt:g} s is not allowed for this scene; allowed: up to "
                f"sph.time_step.max_factor = {scheme.max_time_step_factor:g} x the automatic "
                f"step {auto:.4g} s ({min(limits, key=limits.get)}-limited), the measured "
                f"stable region; set sph.time_step.allow_unstable: true to run it anyway")
        if dt > auto:
            log.warning("fixed time step %.4g s is above the Morris limit %.4g s (%s)", dt,
                        auto, min(limits, key=limits.get))
        return dt, limits
    n = math.ceil(sample_interval / min(limits.values()) - 1e-9)
    return sample_interval / n, limits


class Solver:
    """A prepared SPH run of one scene: arrays allocated, sound speed and dt chosen."""

    def __init__(self, scene, scheme, control):
        self.scene, self.scheme, self.control = scene, scheme, control
        self.sound_speed = choose_sound_speed(scene, scheme)
        self.dt, self.dt_limits = choose_time_step(scene, scheme, self.sound_speed,
                                                   control.sample_interval)
        self.steps_per_sample = int(round(control.sample_interval / self.dt))
        dx = scene.spacing
        h = scheme.smoothing_length_ratio * dx
        self.smoothing_length = h
        self.skin = scheme.skin_ratio * h
        r_list = SUPPORT * h + self.skin
        if min(scene.lx, scene.ly) < 2.0 * r_list:
            raise ValueError(
                f"domain {scene.lx:g} x {scene.ly:g} m is smaller than twice the neighbour "
                f"radius {r_list:g} m; use a finer resolution")
        n = scene.n_fluid
        self.n_total = n_total = n + scene.n_solid
        rho0 = np.full(n_total, scheme.rest_density)
        self.state = integrator.allocate_state(
            np.vstack([scene.positions, scene.solid_positions]),
            np.vstack([scene.velocities, np.zeros_like(scene.solid_positions)]), rho0)
        self.solid_raster = np.ascontiguousarray(scene.solid_raster, dtype=np.bool_)
        mass = scheme.rest_density * dx * dx
        p0 = reference_pressure(self.sound_speed, scheme.rest_density, scheme.gamma)
        v_scale = max(scene.velocity_scale, 1e-30)
        # switched-off terms are None: Numba compiles the pair loop without them
        # (see physics.fluid_rates)
        self.physics = (
            float(mass), float(h), float(scheme.viscosity),
            float(scheme.viscosity_softening * h * h),
            float(scene.body_force[0]), float(scene.body_force[1]),
            float(scheme.rest_density), float(p0), float(scheme.gamma),
            float(scheme.eps1 if scheme.artificial_stress else 0.0),
            float(scheme.background_pressure * p0),
            None if scheme.density == "summation" else True,
            (float(scheme.eps2), int(scheme.stress_exponent), float(1.0 / w_quintic(dx, h)))
            if scheme.artificial_stress else None,
            float(scheme.xsph_eps) if scheme.xsph else None,
            (float(scheme.repulsion_strength * v_scale**2),
             float(scheme.repulsion_cutoff_ratio * dx), float(scheme.repulsion_p1),
             float(scheme.repulsion_p2)) if scheme.wall_repulsion else None,
            float(0.5 * self.dt * scheme.transport_pressure * scheme.rest_density
                  * self.sound_speed**2) if scheme.transport_velocity else None,
            True if scheme.transport_velocity and scheme.drift_correction else None,
            (float(scene.u_wall_bottom), float(scene.u_wall_top))
            if (scene.wall_bottom or scene.wall_top) else None,
            self._no_slip_surface(scene, scheme, dx),
        )
        self.geometry = (float(scene.lx), float(scene.ly), bool(scene.periodic_x),
                         bool(scene.periodic_y), bool(scene.wall_bottom), bool(scene.wall_top),
                         float(scene.u_wall_bottom), float(scene.u_wall_top))
        ncx, ncy = grid_shape(scene.lx, scene.ly, r_list)
        max_nbr = int(math.ceil(1.6 * math.pi * (r_list / dx) ** 2)) + 8
        # fluid pairs once (about half the neighbours) in nbr; solid targets list all their
        # fluid neighbours there, and a fluid particle's side list (solid neighbours,
        # mirror images) can hold as many
        self.grid = (float(r_list), int(ncx), int(ncy), np.zeros(ncx * ncy + 1, np.int64),
                     np.zeros(n_total, np.int64), np.zeros(n_total, np.int64),
                     np.zeros((n_total, max_nbr), np.int32), np.zeros(n_total, np.int32),
                     np.zeros((n, max_nbr), np.int32), np.zeros((n, max_nbr), np.int8),
                     np.zeros(n, np.int32), physics.scatter_buffer(n),
                     physics.pair_weight_buffer(max_nbr))
        self.guard = (int(scheme.check_every), float(scheme.max_density_deviation),
                      float(scheme.max_mach * self.sound_speed))
        self._validate_output_times()

    @staticmethod
    def _no_slip_surface(scene, scheme, dx):
        """The ``surface`` argument of ``physics.solid_boundary_values``: None for Adami's
        no-slip or a scene without solid; else the distance raster, its spacing, the ratio
        cap, the smallest fluid distance [m], the depth of each solid particle [m] (solids
        never move, so once), room for the fluid distances of each step, and whether the
        fit is quadratic (mode quadratic)."""
        if scheme.no_slip == "adami" or scene.n_solid == 0:
            return None
        raster = np.ascontiguousarray(scene.surface_distance, dtype=np.float64)
        spacing = float(scene.surface_spacing)
        depth = np.maximum(-physics.surface_distances(
            np.ascontiguousarray(scene.solid_positions, dtype=np.float64), raster, spacing), 0.0)
        return (raster, spacing, float(scheme.no_slip_max_ratio),
                float(scheme.no_slip_min_distance * dx), depth, np.zeros(scene.n_fluid),
                scheme.no_slip == "quadratic")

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
            pos, vel, rho = self.state[0], self.state[1], self.state[2]
            detail += (f" (particle {culprit} at x = ({pos[culprit, 0]:.4g}, "
                       f"{pos[culprit, 1]:.4g}) m, v = ({vel[culprit, 0]:.3g}, "
                       f"{vel[culprit, 1]:.3g}) m/s, rho = {rho[culprit]:.6g} kg/m^3)")
        raise SimulationDiverged(criterion, step, step * self.dt, detail, remedy, largest_dev)

    def run(self, until=None):
        """Run to the stop criterion; return a :class:`RunResult`. Raises on divergence.

        ``until``, for a run with stop "time" or "steps": a function of the history so far
        (``{"time", "mean_u", "remaining"}``, one entry per sample) called after each
        sample; the run stops early when it returns True (e.g. once a time average is
        known well enough, :func:`sphcore.porous.porous_flow`).
        """
        ctl, n = self.control, self.scene.n_fluid
        if until is not None and ctl.stop == "steady":
            raise ValueError("Solver.run: until is not allowed with stop = 'steady' (the "
                             "steady test decides when that run ends); allowed: stop = "
                             "'time' or 'steps'")
        state = self.state
        pos, vel, rho = state[0], state[1], state[2]
        largest = integrator.rebuild_neighbours(pos, state[11], n, self.n_total, self.geometry,
                                                self.grid)
        if largest > integrator.list_capacity(self.grid):
            # the pair loops would read past the lists' rows: refuse the initial state
            # as advance refuses a clumped state later
            self._raise(integrator.STATUS_NEIGHBOUR_OVERFLOW, 0, -1)
        integrator.compute_rates(state, n, self.n_total, self.physics, self.geometry,
                                 self.grid)
        if ctl.stop == "steps":
            total_steps = ctl.steps
        elif ctl.stop == "time":
            total_steps = int(round(ctl.end_time / self.dt))
        else:
            total_steps = int(math.ceil(ctl.max_time / self.dt))
        detector = SteadyDetector(ctl.steady_tolerance, ctl.steady_consecutive,
                                  ctl.steady_window)
        out_steps = {int(round(t / self.dt)): t for t in ctl.output_times}
        snapshots, history = {}, {"time": [0.0], "mean_u": [float(vel[:n, 0].mean())],
                                  "remaining": [math.inf]}
        step, rebuilds, largest_dev, steady, steady_time = 0, 0, 0.0, False, None
        start = last_log = time.perf_counter()
        log.info("%s: %d particles, dt = %.4g s (%s-limited; limits %s), c_s = %.4g m/s, "
                 "stop = %s", self.scene.name, n, self.dt,
                 min(self.dt_limits, key=self.dt_limits.get) if self.scheme.time_step_mode
                 == "auto" else "fixed",
                 ", ".join(f"{k} {v:.3g}" for k, v in self.dt_limits.items()),
                 self.sound_speed, ctl.stop)
        while step < total_steps:
            chunk = min(self.steps_per_sample, total_steps - step)
            status, done, dev, nreb, culprit, mean_u = integrator.advance(
                chunk, self.dt, state, n, self.n_total, self.physics, self.geometry,
                self.grid, self.skin, self.guard, self.solid_raster,
                float(self.scene.raster_spacing),
                float(self.scene.spacing) if self.scheme.sort_by_cell else 0.0)
            step += done
            rebuilds += nreb
            largest_dev = max(largest_dev, dev)
            if status != integrator.STATUS_OK:
                self._raise(status, step, culprit, largest_dev)
            t = step * self.dt
            steady_now = detector.add(mean_u, t - 0.5 * done * self.dt, t)
            history["time"].append(t)
            history["mean_u"].append(mean_u)
            history["remaining"].append(detector.remaining[-1])
            if step in out_steps:
                snapshots[out_steps[step]] = {"positions": pos[:n].copy(),
                                              "velocities": vel[:n].copy(),
                                              "densities": rho[:n].copy()}
            now = time.perf_counter()
            if now - last_log >= ctl.progress_interval or step >= total_steps:
                rate = step / (now - start)
                left = total_steps - step
                if ctl.stop == "steady":
                    more = detector.time_to_steady() + ctl.steady_consecutive * ctl.sample_interval
                    left = min(left, more / self.dt)
                log.info("step %d/%d  t = %.4f s  %.0f steps/s  remaining change %.2e  "
                         "ETA %.1f s", step, total_steps, t, rate, detector.remaining[-1],
                         left / rate)
                last_log = now
            if ctl.stop == "steady" and steady_now and step >= max(out_steps, default=0):
                steady, steady_time = True, t
                break
            if until is not None and until(history):
                break
        wall = time.perf_counter() - start
        if ctl.stop == "steady" and not steady:
            raise NotSteady(
                f"{self.scene.name}: not steady after run_control.max_time = {ctl.max_time} s "
                f"({step} steps): estimated remaining relative change "
                f"{detector.remaining[-1]:.3g} > run_control.steady_tolerance = "
                f"{ctl.steady_tolerance}; raise max_time or check the run")
        log.info("%s: %d steps in %.2f s (%.0f steps/s, %.3g particle-steps/s), %d list "
                 "rebuilds, max |rho/rho0 - 1| = %.3g", self.scene.name, step, wall,
                 step / wall, n * step / wall, rebuilds, largest_dev)
        return RunResult(snapshots=snapshots, positions=pos[:n].copy(),
                         velocities=vel[:n].copy(), densities=rho[:n].copy(),
                         time=step * self.dt, steps=step, dt=self.dt,
                         sound_speed=self.sound_speed, dt_limits=self.dt_limits,
                         steady=steady, steady_time=steady_time,
                         steady_remaining=detector.remaining[-1], wall_s=wall,
                         max_density_deviation=largest_dev, list_rebuilds=rebuilds,
                         history=history)


def run(scene, scheme, control):
    """Prepare and run a scene; see :class:`Solver`."""
    return Solver(scene, scheme, control).run()


def jit_warmup(*schemes, scenes=("channel", "cell")):
    """Compile (or load from cache) every kernel for each given scheme (none given: the
    default :class:`Scheme`) on a tiny scene of each kind in ``scenes`` ("channel": mirror
    walls, no skeleton; "cell": periodic with solid particles); return seconds taken.

    The pair loops are compiled once per combination of switched-on terms and scene kind
    (see ``physics.fluid_rates``), so a job passes the scheme and scene kind it runs: then
    the run's wall time holds no compilation.
    """
    from .scenes import poiseuille_channel

    from porescale.geometry import cylinder_cell

    from .porous import porous_cell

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
        for scheme in schemes or (Scheme(rest_density=1000.0, viscosity=1.0e-6),):
            for kind in scenes:
                Solver(makers[kind](), scheme, control).run()
    finally:
        log.setLevel(quiet)
    return time.perf_counter() - start
