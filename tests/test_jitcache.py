"""Numba's cache is locked for processes that compile side by side (sphcore.jitcache)."""

import threading
import warnings
import time

import pytest
from numba.core import caching

import sphcore  # noqa: F401  (installs the lock)
from sphcore import jitcache


def test_importing_sphcore_serialises_numba_cache_access():
    assert jitcache.cache_access_serialised()
    jitcache.serialise_cache_access()  # idempotent: no second wrapper
    assert not getattr(caching.IndexDataCacheFile.save.__wrapped__, "holds_index_lock", False)


def _two_saves_at_once(tmp_path, monkeypatch, save):
    """Two writers save two keys of one index at once, each reading the index 0.2 s before
    it writes (the window in which numba/numba#4807 loses or swaps entries)."""
    read_index = caching.IndexDataCacheFile._load_index

    def slow_read(self):
        overloads = read_index(self)
        time.sleep(0.2)
        return overloads

    monkeypatch.setattr(caching.IndexDataCacheFile, "_load_index", slow_read)
    monkeypatch.setattr(caching.IndexDataCacheFile, "save", save)
    cache_file = caching.IndexDataCacheFile(str(tmp_path), "pair_sum", source_stamp=(0.0, 1))
    writers = [threading.Thread(target=cache_file.save, args=(key, f"code of {key}"))
               for key in ("float64 signature", "int64 signature")]
    for writer in writers:
        writer.start()
    for writer in writers:
        writer.join()
    monkeypatch.setattr(caching.IndexDataCacheFile, "_load_index", read_index)
    return {key: cache_file.load(key) for key in ("float64 signature", "int64 signature")}


def test_saves_at_the_same_time_keep_both_entries(tmp_path, monkeypatch):
    loaded = _two_saves_at_once(tmp_path, monkeypatch, caching.IndexDataCacheFile.save)
    assert loaded == {"float64 signature": "code of float64 signature",
                      "int64 signature": "code of int64 signature"}


def test_without_the_lock_the_same_saves_lose_an_entry(tmp_path, monkeypatch):
    """The race is real: Numba's own save, unlocked, keeps only one of the two keys."""
    unlocked = caching.IndexDataCacheFile.save.__wrapped__
    loaded = _two_saves_at_once(tmp_path, monkeypatch, unlocked)
    assert list(loaded.values()).count(None) == 1


@pytest.mark.skipif(jitcache.fcntl is None, reason="no flock on this platform")
def test_the_lock_excludes_a_second_holder(tmp_path):
    index = tmp_path / "f.nbi"
    with jitcache.index_lock(index):
        with open(f"{index}.lock", "a") as other:
            with pytest.raises(BlockingIOError):
                jitcache.fcntl.flock(other, jitcache.fcntl.LOCK_EX | jitcache.fcntl.LOCK_NB)


def test_a_variant_that_fails_to_compile_names_its_scene_and_error():
    from sphcore.simulation import Scheme, jit_warmup_side_by_side

    failed = r"(?s)JIT compile of a corner variant failed.*scene kind 'corner'"
    with pytest.raises(RuntimeError, match=failed):
        jit_warmup_side_by_side({"bad": (Scheme.default(), "corner")}, processes=1)


@pytest.mark.skipif(jitcache.fcntl is None, reason="no flock on this platform")
def test_a_filesystem_without_flock_warns_once_and_runs_unlocked(tmp_path, monkeypatch):
    def no_flock(handle, operation):
        raise OSError(38, "Function not implemented")

    monkeypatch.setattr(jitcache.fcntl, "flock", no_flock)
    ran = []
    with pytest.warns(RuntimeWarning, match="cannot be locked"):
        for _ in range(3):
            with jitcache.index_lock(tmp_path / "f.nbi"):
                ran.append(True)
    assert ran == [True, True, True]
    with warnings.catch_warnings():
        warnings.simplefilter("error")             # no second warning for this directory
        with jitcache.index_lock(tmp_path / "g.nbi"):
            pass
