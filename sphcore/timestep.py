"""Artificial sound speed and time-step criteria of Morris, Fox & Zhu (1997).

Sound speed: c_s^2 = max(V^2, nu V / L, b L) / delta, so that density varies by about delta
(the allowed relative density variation) under the flow's velocity V [m/s], viscous stresses
and body force b [N/kg] over the length scale L [m].

Time step: dt = min(C_cfl h / (c_s + V), C_visc h^2 / nu, C_force sqrt(h / |b|)), with safety
factors from the config (``sph.time_step``: cfl, viscous, force; Morris's are 0.25, 0.125,
0.25).
"""

import math


def morris_sound_speed(velocity_scale, length_scale, viscosity, body_force, density_variation):
    """Sound speed [m/s] from the Morris criteria for an allowed density variation delta."""
    squared = max(velocity_scale**2, viscosity * velocity_scale / length_scale,
                  abs(body_force) * length_scale)
    return math.sqrt(squared / density_variation)


def time_step_limits(smoothing_length, sound_speed, velocity_scale, viscosity, body_force,
                     cfl, viscous, force, viscous_implicit=None):
    """Each stable time-step bound [s] by name; the step to use is their minimum, with
    "viscous_implicit" (given a factor: the implicit viscous step's bound) in place of
    "viscous" where the viscous term is taken implicitly."""
    limits = {
        "cfl": cfl * smoothing_length / (sound_speed + velocity_scale),
        "viscous": viscous * smoothing_length**2 / viscosity,
    }
    if viscous_implicit is not None:
        limits["viscous_implicit"] = viscous_implicit * smoothing_length**2 / viscosity
    if body_force != 0.0:
        limits["force"] = force * math.sqrt(smoothing_length / abs(body_force))
    return limits
