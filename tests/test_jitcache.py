"""Numba's cache is locked for processes that compile side by side, and the compiled-only
functions are reached from compiled code only (sphcore.jitcache)."""

import ast
import importlib
import pkgutil
import threading
import time
import warnings
from pathlib import Path

import pytest
from numba.core import caching

import sphcore  # (importing it installs the lock)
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


def _compiled_only_names():
    """{module name: names of its functions built by jitcache.compiled_only} over sphcore."""
    names = {}
    for info in pkgutil.iter_modules(sphcore.__path__):
        module = importlib.import_module(f"sphcore.{info.name}")
        names[info.name] = {name for name, value in vars(module).items()
                            if getattr(value, "targetoptions", {}).get("no_cpython_wrapper")
                            and getattr(value, "__module__", None) == module.__name__}
    return names


def _imported_module(node):
    """The absolute module an ``ImportFrom`` node imports from (relative: within sphcore)."""
    if not node.level:
        return node.module or ""
    return "sphcore" + (f".{node.module}" if node.module else "")


def _python_level_calls(path, sphcore_modules):
    """(line, dotted callee) of every call made outside compiled function bodies, with names
    bound by imports resolved to the sphcore module or function they stand for."""
    tree = ast.parse(path.read_text())
    bound = {}                          # local name -> "sphcore.<module>[.<function>]"
    if path.parent.name == "sphcore":
        bound.update({name: f"sphcore.{path.stem}.{name}"
                      for name in sphcore_modules.get(path.stem, ())})
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            module = _imported_module(node)
            if module.split(".")[0] == "sphcore":
                for alias in node.names:
                    bound[alias.asname or alias.name] = f"{module}.{alias.name}"
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.split(".")[0] == "sphcore":
                    bound[alias.asname or alias.name.split(".")[0]] = (
                        alias.name if alias.asname else "sphcore")
    calls = []

    def visit(node):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and any(
                "njit" in ast.unparse(d) or "compiled_only" in ast.unparse(d)
                for d in node.decorator_list):
            return                      # a compiled body may call compiled-only functions
        if isinstance(node, ast.Call):
            head, *rest = ast.unparse(node.func).split("(")[0].split(".")
            if head in bound:
                calls.append((node.lineno, ".".join([bound[head], *rest])))
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return calls


def test_no_python_code_calls_a_compiled_only_function():
    # such a call would crash the interpreter; only compiled sphcore code may make it
    names = _compiled_only_names()
    assert {"evaluate_rates", "summation_density", "_task_pair_sums", "fluid_rates",
            "build_verlet_list", "rebuild_neighbours"} <= set().union(*names.values())
    forbidden = {f"sphcore.{module}.{name}" for module, members in names.items()
                 for name in members}
    root = Path(__file__).resolve().parents[1]
    files = sorted((root / "sphcore").glob("*.py"))
    for folder in ("porescale", "femref", "workflow/scripts", "tests"):
        files += sorted((root / folder).rglob("*.py"))
    for path in files:
        for line, callee in _python_level_calls(path, names):
            assert callee not in forbidden, f"{path.name}:{line} calls {callee} from Python"


def test_the_pair_sums_are_never_compiled_with_an_unsigned_index():
    # a parallel loop's index is unsigned in its worker and signed where Numba first types
    # the loop: without the cast in rates.fluid_rates the pair sums compile twice per
    # variant. Reads Numba's private cache index: a Numba that changes it makes this test
    # error.
    from sphcore import rates
    from sphcore.simulation import jit_warmup

    jit_warmup(scenes=("cell",))
    cached = [str(key[0]) for key in rates._task_pair_sums._cache._cache_file._load_index()]
    unsigned = [signature for signature in cached if signature.startswith("(uint64")]
    assert cached and not unsigned, f"{len(unsigned)} of {len(cached)} cached signatures " \
        "of the pair sums take an unsigned task index"
