"""PySPH's Poiseuille example (pysph/examples/poiseuille.py, TVF scheme) configured to this
study's channel; runs in the peer environment (numpy and pysph only, none of our packages).

    python pysph_poiseuille.py SETTINGS.json OUT.npz

SETTINGS.json (SI units): width [m] (channel width = periodic length), resolution
(particles across), smoothing_length_ratio (h / dx), density [kg/m^3], viscosity [m^2/s],
body_force [N/kg], sound_speed [m/s], dt [s], steps, output_every (steps between saved
fluid states, 0: none), openmp (bool), output_dir.

What differs from the example: the geometry (the example's channel is 1 x 0.4 in its own
units, Re 0.0125), dx, h / dx, c0 and dt are set from SETTINGS; fluid and wall particles,
their 5 dx of wall layers, the TVF scheme with p0 = pb = rho0 c0^2 and the quintic kernel are
the example's. Writes OUT.npz: the saved times and fluid (y, u) at each, and the counts and
timings (setup_s = set-up including the Cython compile, solve_s = the time-stepping only).
"""

import json
import sys
import time

import numpy as np
from pysph.base.nnps import DomainManager
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.sph.scheme import TVFScheme

settings = json.load(open(sys.argv[1]))
OUT = sys.argv[2]
S = settings
dx = S["width"] / S["resolution"]
h0 = S["smoothing_length_ratio"] * dx


class Poiseuille(Application):
    def initialize(self):
        self.saved_t, self.saved_y, self.saved_u = [], [], []

    def create_scheme(self):
        return TVFScheme(["fluid"], ["channel"], dim=2, rho0=S["density"], c0=None,
                         nu=S["viscosity"], p0=None, pb=None, h0=h0, gx=None)

    def configure_scheme(self):
        c0 = S["sound_speed"]
        p0 = c0**2 * S["density"]
        self.scheme.configure(c0=c0, p0=p0, pb=p0, gx=S["body_force"])
        self.scheme.configure_solver(tf=S["dt"] * S["steps"] * (1 + 1e-9), dt=S["dt"],
                                     pfreq=10**9, adaptive_timestep=False)

    def create_domain(self):
        return DomainManager(xmin=0, xmax=S["width"], periodic_in_x=True)

    def create_particles(self):
        L = S["width"]
        ghost_extent = 5 * dx
        _x = np.arange(dx / 2, L, dx)
        x, y = np.meshgrid(_x, np.arange(dx / 2, L, dx))
        fluid = get_particle_array(name="fluid", x=x.ravel(), y=y.ravel())
        x, y = np.meshgrid(_x, np.arange(L + dx / 2, L + dx / 2 + ghost_extent, dx))
        tx, ty = x.ravel(), y.ravel()
        x, y = np.meshgrid(_x, np.arange(-dx / 2, -dx / 2 - ghost_extent, -dx))
        channel = get_particle_array(name="channel", x=np.concatenate([tx, x.ravel()]),
                                     y=np.concatenate([ty, y.ravel()]))
        self.scheme.setup_properties([fluid, channel])
        for pa in (fluid, channel):
            pa.m[:] = dx * dx * S["density"]
            pa.rho[:] = S["density"]
            pa.V[:] = 1.0 / (dx * dx)
            pa.h[:] = h0
        return [fluid, channel]

    def post_step(self, solver):
        every = S["output_every"]
        if every and solver.count % every == 0:
            fluid = self.particles[0]
            self.saved_t.append(solver.t)
            self.saved_y.append(fluid.y.copy())
            self.saved_u.append(fluid.u.copy())


argv = ["--disable-output", "-q", "-d", S["output_dir"]] + (["--openmp"] if S["openmp"]
                                                             else [])
app = Poiseuille()
t0 = time.perf_counter()
app.setup(argv)
setup_s = time.perf_counter() - t0
t0 = time.perf_counter()
app.solver.solve(False)
solve_s = time.perf_counter() - t0
fluid, channel = app.particles
np.savez(OUT, t=np.array(app.saved_t), y=np.array(app.saved_y), u=np.array(app.saved_u),
         n_fluid=fluid.num_real_particles, n_wall=channel.num_real_particles,
         steps=app.solver.count, setup_s=setup_s, solve_s=solve_s, dt=S["dt"])
print(json.dumps({"n_fluid": int(fluid.num_real_particles),
                  "n_wall": int(channel.num_real_particles), "steps": int(app.solver.count),
                  "setup_s": setup_s, "solve_s": solve_s}))
