"""The stability sweeps as one job runs them (porescale.stability): the unperturbed scheme
compiled first, then one run per value of one parameter, each run described in the log."""

from sphcore.simulation import Scheme, jit_warmup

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
