"""The stability sweeps as one job runs them (porescale.stability): the unperturbed scheme
compiled first, then one run per value of one parameter, each run described in the log."""

from sphcore.simulation import Scheme, jit_warmup

from .array_sweep import fem_point
from .geometry import cylinder_for_solid_fraction
from .stability import describe, run_case, run_cell_case


def _compile(fluid, sph, scene, log):
    """JIT compile / cache load time [s] of the unperturbed scheme; a sweep that switches a
    term compiles its own variant."""
    compile_s = jit_warmup(Scheme.from_config(fluid, sph), scenes=(scene,))
    log.info("JIT compile / cache load: %.2f s", compile_s)
    return compile_s


def channel_sweep(parameter, values, stability, fluid, sph, width, body_force, log,
                  steady=None):
    """The Poiseuille channel (``width`` [m], ``body_force`` [N/kg]) at every value of
    ``parameter``; ``viscous_check`` is the time-step sweep once more at its own, finer
    resolution, where the viscous limit sets dt, so that the Fourier number rises while the
    Courant number stays low. ``steady``: the channels' run_control, whose steady test stops
    a run once its verdict is known. Returns the record: parameter, entries, compile_s."""
    compile_s = _compile(fluid, sph, "channel", log)
    st = stability
    entries = []
    if parameter == "viscous_check":
        for value in values["time_step_factor"]:
            e = run_case("time_step_factor", value, values["resolution"], width, fluid, sph,
                         values["end_time"], st["error_bound"], st["seed"], body_force,
                         case=f"poiseuille_n{values['resolution']}", steady=steady)
            e["label"] = f"Poiseuille, {values['resolution']} across, viscous term explicit"
            entries.append(e)
            log.info("viscous check, %d across: %s", values["resolution"],
                     describe(e, "L2 error"))
    else:
        for value in values:
            e = run_case(parameter, value, st["resolution"], width, fluid, sph,
                         st["end_time"], st["error_bound"], st["seed"], body_force,
                         steady=steady)
            entries.append(e)
            log.info("%s", describe(e, "L2 error"))
    return {"parameter": parameter, "entries": entries, "compile_s": compile_s}


def cell_sweep(parameter, values, stability, seed, cell, fluid, sph, body_force, fem, log,
               steady=None):
    """A regular ``cell`` at every value of ``parameter``, errors against the converged FEM
    permeability of the cell's FEM record ``fem`` (fem.k_darcy [m^2], reynolds); ``steady``:
    the cells' run_control, whose steady test stops a run once its verdict is known. Returns
    the record: parameter, entries, compile_s."""
    compile_s = _compile(fluid, sph, "cell", log)
    entries = []
    for value in values:
        e = run_cell_case(parameter, value, cell, stability["resolution"], fluid, sph,
                          body_force, stability["end_time"], fem["fem"]["k_darcy"],
                          fem["reynolds"], stability["error_bound"], seed, steady=steady)
        entries.append(e)
        log.info("%s", describe(e, "k error"))
    return {"parameter": parameter, "entries": entries, "compile_s": compile_s}


def porous_viscous_check(values, stability, seed, fluid, sph, cell_size, body_force,
                         array_fem, log, steady=None):
    """The time-step sweep on a porous scene where the viscous limit sets dt: the
    square-array cell of ``values["solid_fraction"]`` (cell side ``cell_size`` [m]) at
    ``values["resolution"]`` across, one run per ``values["time_step_factor"]`` for
    ``values["end_time"]`` [s], with ``sph`` as given (the caller makes its viscous term
    explicit: this sweep measures the explicit step's Fourier edge beside solid particles).
    Errors against the Navier-Stokes FEM k of the FEM sweep record ``array_fem`` at the same
    body force, the velocity scale its peak speed as in the sweep's SPH runs; ``stability``:
    the cell study's error_bound. Returns the record: parameter, entries, compile_s."""
    compile_s = _compile(fluid, sph, "cell", log)
    fraction, resolution = values["solid_fraction"], values["resolution"]
    point = fem_point(array_fem, fraction, "stability.cylinder.viscous_check.solid_fraction")
    if point["body_force"] != body_force:
        raise ValueError(f"cells.body_force: {body_force:g} N/kg is not allowed here; "
                         f"allowed: the FEM sweep's, {point['body_force']:g} N/kg")
    cell = cylinder_for_solid_fraction(fraction, cell_size)
    case = f"square_array_c{fraction:g}_n{resolution}"
    entries = []
    for value in values["time_step_factor"]:
        e = run_cell_case("time_step_factor", value, cell, resolution, fluid, sph, body_force,
                          values["end_time"], point["k_navier_stokes"], point["reynolds"],
                          stability["error_bound"], seed, steady=steady,
                          velocity_scale=point["peak_speed"], case=case)
        e["label"] = (f"square array, solid fraction {fraction:g}, {resolution} across, "
                      f"viscous term explicit")
        entries.append(e)
        log.info("viscous check, %s: %s", case, describe(e, "k error"))
    return {"parameter": "viscous_check", "entries": entries, "compile_s": compile_s}
