import logging
import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from porescale import config as study_config
from porescale.config import scheme as scheme_config

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="session")
def config():
    return study_config.load(ROOT / "config" / "config.yaml")


def pytest_configure(config):
    """Under pytest-xdist, share the cores between the workers instead of each running a
    thread per core."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    if workers > 1:
        import numba

        numba.set_num_threads(max(1, min(numba.config.NUMBA_NUM_THREADS,
                                         (os.cpu_count() or 1) // workers)))


@pytest.fixture(scope="session")
def test_yaml_study(tmp_path_factory):
    """The whole workflow on config/test.yaml in a scratch directory, then Snakemake's own
    report of it: (work directory, the --report run). Several minutes: for tests marked
    slow, each also marked ``xdist_group("test_yaml_workflow")`` so that one worker runs it
    once for all of them."""
    work = tmp_path_factory.mktemp("test_yaml_study")
    base = [sys.executable, "-m", "snakemake", "--snakefile", str(ROOT / "Snakefile"),
            "--directory", str(work), "--configfile", str(ROOT / "config" / "test.yaml"),
            "--cores", "2"]
    out = subprocess.run(base, capture_output=True, text=True, timeout=1800)
    assert out.returncode == 0, out.stderr[-4000:]
    report = subprocess.run(base + ["--report", str(work / "snakemake_report.html")],
                            capture_output=True, text=True, timeout=600)
    return work, report


@pytest.fixture(autouse=True)
def _quiet_solver():
    logging.getLogger("sphcore").setLevel(logging.WARNING)


def study_scheme(config, **overrides):
    """The study's SPH scheme from the config, with attributes overridden."""
    from sphcore.simulation import Scheme

    s = Scheme.from_config(config["fluid"], scheme_config(config, config["study_scheme"]))
    return s.changed(**overrides)


def rates(solver):
    """(acceleration, density rate, drift velocity) of a prepared solver's initial state."""
    solver.start()
    p = solver.particles
    return p.acceleration, p.density_rate, p.drift


def dw_quintic(r, h):
    """Radial derivative dW/dr [1/m^3] of the quintic spline, piecewise: the reference the
    solver's branch-free ``sphcore.kernel.w_dw_quintic`` is checked against."""
    q = r / h
    if q >= 3.0:
        return 0.0
    d = -5.0 * (3.0 - q) ** 4
    if q < 2.0:
        d += 30.0 * (2.0 - q) ** 4
        if q < 1.0:
            d -= 75.0 * (1.0 - q) ** 4
    return 7.0 / (478.0 * math.pi * h * h) * d / h
