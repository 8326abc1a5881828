"""The code's shape: what imports what, and the size of the solver's functions."""

import ast
import os
import subprocess
import sys

import pytest

from conftest import ROOT

PACKAGES = ("sphcore", "femref", "porescale")


def _modules():
    """{module name: parsed source} of the three packages."""
    out = {}
    for package in PACKAGES:
        for path in sorted((ROOT / package).glob("*.py")):
            name = package if path.stem == "__init__" else f"{package}.{path.stem}"
            out[name] = (path, ast.parse(path.read_text()))
    return out


def _imports(name, tree):
    """Modules of the three packages that module ``name`` imports (anywhere in it)."""
    package = name.split(".")[0]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                base = package + ("." + base if base else "")
            found.add(base)
            found.update(f"{base}.{alias.name}" for alias in node.names)
    return {m for m in found if m.split(".")[0] in PACKAGES}


def _graph():
    modules = _modules()
    return {name: {m for m in _imports(name, tree) if m in modules and m != name}
            for name, (_, tree) in modules.items()}


def test_sphcore_takes_only_the_geometry_from_the_study_package_and_nothing_from_femref():
    for name, imported in _graph().items():
        if name.startswith("sphcore"):
            outside = {m for m in imported if not m.startswith("sphcore")}
            assert outside <= {"porescale", "porescale.geometry"}, (name, outside)
        if name.startswith("femref"):
            assert not {m for m in imported if m.startswith("sphcore")}, name


def test_no_import_cycles():
    graph = _graph()

    def reach(start):
        seen, todo = set(), [start]
        while todo:
            for nxt in graph.get(todo.pop(), ()):
                # a package's __init__ is what importing a submodule runs first
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        return seen

    for name in graph:
        assert name not in reach(name), f"{name} imports itself through {sorted(reach(name))}"


def test_solver_functions_are_short_and_take_few_arguments():
    # named containers count as one argument each
    for name, (path, tree) in _modules().items():
        if not name.startswith("sphcore"):
            continue
        for node in ast.walk(tree):
            if isinstance(node, ast.FunctionDef):
                lines = node.end_lineno - node.lineno + 1
                args = len(node.args.args) + len(node.args.kwonlyargs)
                assert lines <= 80, f"{path.name}:{node.lineno} {node.name}: {lines} lines"
                assert args <= 12, f"{path.name}:{node.lineno} {node.name}: {args} arguments"


def test_importing_sphcore_deletes_no_cache_directory(tmp_path):
    # a cache of another source version, in the default cache location, survives an import
    stale = ROOT / "sphcore" / "__pycache__" / "numba-0000000000000000"
    stale.mkdir(parents=True, exist_ok=True)
    marker = stale / "kept"
    marker.write_text("")
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    try:
        subprocess.run([sys.executable, "-c", "import sphcore"], check=True, env=env,
                       cwd=tmp_path)
        assert marker.exists()
    finally:
        marker.unlink(missing_ok=True)
        stale.rmdir()


@pytest.mark.parametrize("package", PACKAGES)
def test_every_module_is_documented(package):
    for path in sorted((ROOT / package).glob("*.py")):
        assert ast.get_docstring(ast.parse(path.read_text())), path.name
