"""Helpers for workflow jobs: logging to the job's log file, thread count, provenance."""

import hashlib
import logging
import os
import platform
import re
import sys
from importlib import metadata
from pathlib import Path


def setup_logging(log_path=None, level=logging.INFO):
    """Send log records to stderr and, if given, to the job's log file."""
    handlers = [logging.StreamHandler(sys.stderr)]
    if log_path:
        os.makedirs(os.path.dirname(log_path) or ".", exist_ok=True)
        handlers.append(logging.FileHandler(log_path, mode="w"))
    logging.basicConfig(level=level, handlers=handlers, force=True,
                        format="%(asctime)s %(name)s %(levelname)s %(message)s")
    logging.getLogger("skfem").setLevel(logging.WARNING)   # per-assembly chatter
    return logging.getLogger("workflow")


def set_threads(threads):
    """Use `threads` Numba threads (the job's Snakemake `threads:`)."""
    import numba

    numba.set_num_threads(max(1, min(int(threads), numba.config.NUMBA_NUM_THREADS)))
    return numba.get_num_threads()


def software_versions():
    """Versions of the interpreter and the study's main packages."""
    versions = {"python": platform.python_version()}
    for name in ("numpy", "numba", "scikit-fem", "gmsh", "snakemake", "scipy", "matplotlib",
                 "pandas"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return versions


def machine():
    """CPU count, platform and processor of this machine, with the processor's model name
    where Linux gives it (/proc/cpuinfo)."""
    out = {"cpus": os.cpu_count(), "platform": platform.platform(),
           "processor": platform.processor() or platform.machine()}
    try:
        model = re.search(r"^model name\s*:\s*(.+)$", Path("/proc/cpuinfo").read_text(), re.M)
    except OSError:
        model = None
    if model:
        out["cpu_model"] = model.group(1).strip()
    return out


def source_fingerprint(package_dir, exclude=(), only=None):
    """Short hash of the *.py sources of a package directory (code version of a job):
    all of them but ``exclude``, or only the file names in ``only``."""
    digest = hashlib.sha1()
    for path in sorted(Path(package_dir).glob("*.py")):
        if path.name in exclude or (only is not None and path.name not in only):
            continue
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]
