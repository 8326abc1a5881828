"""Numba's on-disk cache made safe for processes that compile at the same time, and the
decorator of the compiled-only functions (:func:`compiled_only`).

Numba saves a new cache entry by reading the function's index file, picking the first free
data-file number and writing index and data (numba/numba#4807, #10128: open). Two processes
that compile two signatures of one function at once can pick the same number, and the index
can then name the other process's machine code for a signature: a later job loads it and
crashes or computes garbage. The study runs such processes side by side (the JIT job's
variants, two stability jobs at a time, the test workers), so every save and load holds an
exclusive lock on a file beside the index, which makes read-modify-write of the index atomic.
"""

import contextlib
import functools
import os
import warnings

from numba import njit
from numba.core import caching

try:
    import fcntl
except ImportError:  # no flock (Windows): processes must not compile side by side there
    fcntl = None


def compiled_only(**options):
    """``njit(cache=True, **options)`` for a function that only other compiled functions
    call: Numba then builds no Python or C entry for it. Such an entry would unbox every
    array of the state containers (Particles, NeighbourLists, Terms) as a separate value,
    a large share of the generated code and of the cold compile (docs/decisions.md, D63,
    D64). Calling such a function from Python crashes the interpreter: the time stepping has
    the one entry point ``integrator.advance``, and the unit tests reach the others through
    ``tests/compiled_entries.py``."""
    return njit(cache=True, no_cpython_wrapper=True, no_cfunc_wrapper=True, **options)


@contextlib.contextmanager
def index_lock(index_path):
    """Hold an exclusive advisory lock on ``<index_path>.lock`` (created if missing)."""
    if fcntl is None:
        yield
        return
    os.makedirs(os.path.dirname(os.fspath(index_path)) or ".", exist_ok=True)
    with open(f"{index_path}.lock", "a") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX)
        except OSError as err:  # a filesystem without flock (e.g. Lustre without -o flock)
            _warn_unlocked(index_path, err)
            yield
            return
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


_UNLOCKED_DIRECTORIES = set()


def _warn_unlocked(index_path, err):
    """Warn once per cache directory that its files cannot be locked."""
    directory = os.path.dirname(os.fspath(index_path))
    if directory in _UNLOCKED_DIRECTORIES:
        return
    _UNLOCKED_DIRECTORIES.add(directory)
    warnings.warn(f"Numba's cache at {directory} cannot be locked ({err}): processes must "
                  f"not compile the SPH kernels side by side there (set NUMBA_CACHE_DIR to a "
                  f"local disk)", RuntimeWarning, stacklevel=3)


def _locked(method):
    @functools.wraps(method)
    def under_lock(self, *args):
        with index_lock(self._index_path):
            return method(self, *args)

    under_lock.holds_index_lock = True
    return under_lock


def serialise_cache_access():
    """Wrap Numba's cache-file ``save`` and ``load`` in :func:`index_lock` (idempotent)."""
    cache_file = caching.IndexDataCacheFile
    for name in ("save", "load"):
        method = getattr(cache_file, name)
        if not getattr(method, "holds_index_lock", False):
            setattr(cache_file, name, _locked(method))


def cache_access_serialised():
    """True when every save and load of Numba's cache holds the index lock."""
    cache_file = caching.IndexDataCacheFile
    return all(getattr(getattr(cache_file, name), "holds_index_lock", False)
               for name in ("save", "load"))
