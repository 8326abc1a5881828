"""Channel-flow validation: run Poiseuille or Couette start-up flow and measure the error
against the series solutions (``analytic``) at the requested times and at steady state.

Error norms (../shared/SUMMARY.md), over the N fluid particles at their current y:
  l2_rel_error  = ||u_sph - u_exact||_2 / (sqrt(N) max|u_exact(steady)|)
  max_rel_error = max |u_sph - u_exact| / max|u_exact(steady)|
"""

import math

import numpy as np

from sphcore import analytic, scenes
from sphcore.simulation import Control, Scheme, Solver

FLOWS = ("poiseuille", "couette")


def channel_scene(flow, resolution, width, fluid, flow_params):
    """Scene of the named channel flow at a resolution (particles across)."""
    if flow == "poiseuille":
        return scenes.poiseuille_channel(resolution, width, flow_params["body_force"],
                                         fluid["kinematic_viscosity"])
    if flow == "couette":
        return scenes.couette_channel(resolution, width, flow_params["wall_velocity"])
    raise ValueError(f"flow = {flow!r} is not allowed; allowed: {', '.join(FLOWS)}")


def exact_profile(flow, y, t, width, fluid, flow_params, terms=400):
    """Series solution u_x(y, t) [m/s]; t = inf for the steady profile."""
    nu = fluid["kinematic_viscosity"]
    if flow == "poiseuille":
        return analytic.poiseuille(y, t, flow_params["body_force"], nu, width, terms)
    return analytic.couette(y, t, flow_params["wall_velocity"], nu, width, terms)


def reference_speed(flow, width, fluid, flow_params):
    """max |u_exact(steady)| [m/s], the normalisation of the error norms."""
    if flow == "poiseuille":
        return analytic.poiseuille_peak(flow_params["body_force"],
                                        fluid["kinematic_viscosity"], width)
    return abs(flow_params["wall_velocity"])


def profile_errors(positions, velocities, t, flow, width, fluid, flow_params, terms=400):
    """(l2_rel_error, max_rel_error) of the particles' u_x against the series at time t."""
    exact = exact_profile(flow, positions[:, 1], t, width, fluid, flow_params, terms)
    diff = velocities[:, 0] - exact
    scale = reference_speed(flow, width, fluid, flow_params)
    return (float(np.sqrt(np.mean(diff**2)) / scale), float(np.max(np.abs(diff)) / scale))


def layer_profile(positions, velocities, resolution, width):
    """Row-averaged u_x [m/s] in `resolution` layers across the channel: (y, u, count)."""
    edges = np.linspace(0.0, width, resolution + 1)
    idx = np.clip(np.digitize(positions[:, 1], edges) - 1, 0, resolution - 1)
    count = np.bincount(idx, minlength=resolution)
    u_sum = np.bincount(idx, weights=velocities[:, 0], minlength=resolution)
    y_sum = np.bincount(idx, weights=positions[:, 1], minlength=resolution)
    safe = np.maximum(count, 1)
    return y_sum / safe, u_sum / safe, count


def run_channel(flow, resolution, width, fluid, sph, run_control, flow_params,
                output_times=(), series_terms=400):
    """Run one channel case and measure it. Returns (record, profiles, history).

    record: the ``validation`` entry of SUMMARY.md (without compile_s); profiles: list of
    dicts (time label, y, u_sph, u_exact) per output time and steady; history: mean-velocity
    samples. Raises SimulationDiverged / NotSteady on failure.
    """
    scene = channel_scene(flow, resolution, width, fluid, flow_params)
    scheme = Scheme.from_config(fluid, sph)
    control = Control.from_config(run_control, output_times)
    result = Solver(scene, scheme, control).run()
    states = [(t, s["positions"], s["velocities"]) for t, s in sorted(result.snapshots.items())]
    states.append((math.inf, result.positions, result.velocities))
    labels, l2, mx, profiles = [], [], [], []
    for t, pos, vel in states:
        e2, emax = profile_errors(pos, vel, t, flow, width, fluid, flow_params, series_terms)
        label = "steady" if math.isinf(t) else t
        labels.append(label)
        l2.append(e2)
        mx.append(emax)
        y, u, _ = layer_profile(pos, vel, resolution, width)
        profiles.append({"time": label, "y": y, "u_sph": u,
                         "u_exact": exact_profile(flow, y, t, width, fluid, flow_params,
                                                  series_terms)})
    # the final state against the series at the stop time: the discretisation error without
    # the remainder of the start-up transient that the steady comparison includes
    final_l2, final_max = profile_errors(result.positions, result.velocities, result.time, flow,
                                         width, fluid, flow_params, series_terms)
    record = {
        "flow": flow, "resolution": int(resolution), "particles": int(scene.n_fluid),
        "times": labels, "l2_rel_error": l2, "max_rel_error": mx,
        "steps": int(result.steps), "dt": result.dt, "sound_speed": result.sound_speed,
        "steady_time": result.steady_time if result.steady else None,
        "steady_remaining": result.steady_remaining,
        "final_l2_rel_error": final_l2, "final_max_rel_error": final_max,
        "end_time": result.time, "wall_s": result.wall_s,
        "steps_per_s": result.steps / result.wall_s,
        "particle_steps_per_s": result.particle_steps_per_s,
        "dt_limits": result.dt_limits, "time_step_mode": scheme.time_step_mode,
        "implicit_viscosity": result.implicit_viscosity,
        "max_density_deviation": result.max_density_deviation,
        "list_rebuilds": result.list_rebuilds,
        "reference_speed": reference_speed(flow, width, fluid, flow_params),
    }
    return record, profiles, result.history
