"""Weakly compressible SPH for pore-scale flow (Morris 1997 scheme), hot loops in Numba.

Modules:
  kernel      quintic spline and a pair's kernel values
  eos         Tait equation of state
  terms       one function per physics term (pressure, viscosity, stress, XSPH, ...)
  rates       the pair passes that assemble the terms (rates, summation density)
  boundaries  mirror walls, wall repulsion, no-slip boundary values of solid particles
  neighbours  cell-linked list and Verlet lists with periodic and mirror images
  jitcache    Numba's on-disk cache, locked for processes that compile side by side, and
              the decorator of the functions only compiled code calls
  state       the named containers of particles, lists, domain and parameters
  integrator  time stepping and the divergence guard, in Numba
  timestep    sound speed and time-step criteria
  steady      steady-state detection
  simulation  Scheme, Control and the Solver that drives a run
  scenes, porous  initial particle layouts (channels, boxes, porous cells)
  analytic    series solutions of the channel flows

All quantities are SI: m, s, kg, Pa, N/kg (= m/s^2) for body forces.
"""

import hashlib
import os
from pathlib import Path

import numba

from sphcore.jitcache import serialise_cache_access

__version__ = "0.1.0"


def source_fingerprint():
    """Short hash of every sphcore source file.

    Numba's on-disk cache checks only the source file of each cached function, not those of
    the functions it calls: after an edit of rates.py, a cached integrator.advance would
    still link the old rates and can crash. Keying the cache directory by this fingerprint
    makes any source edit start from a clean cache (old directories are left in place)."""
    digest = hashlib.sha1()
    for path in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


_base = numba.config.CACHE_DIR or os.path.join(os.path.dirname(__file__), "__pycache__")
numba.config.CACHE_DIR = os.path.join(_base, f"numba-{source_fingerprint()}")
serialise_cache_access()
