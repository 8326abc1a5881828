"""Atomic result files: written to a temporary sibling, then renamed into place, so an
interrupted job never leaves a file that looks complete."""

import json
import math
import os
import tempfile
from pathlib import Path


def _atomic_write(path, write):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".part")
    try:
        with os.fdopen(fd, "w") as f:
            write(f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def without_non_finite(data, where="data"):
    """Copy of nested data with NaN/inf dict values removed (a value not computed is absent).

    A non-finite number inside a list has no key to drop and raises ValueError.
    """
    if isinstance(data, dict):
        out = {}
        for k, v in data.items():
            if isinstance(v, float) and not math.isfinite(v):
                continue
            out[k] = without_non_finite(v, f"{where}.{k}")
        return out
    if isinstance(data, (list, tuple)):
        for i, v in enumerate(data):
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(f"{where}[{i}] = {v} is not a finite number")
        return [without_non_finite(v, f"{where}[{i}]") for i, v in enumerate(data)]
    return data


def write_json(path, data):
    """Write ``data`` as indented, strict JSON atomically; non-finite values are dropped."""
    clean = without_non_finite(data)
    _atomic_write(path, lambda f: json.dump(clean, f, indent=2, sort_keys=False,
                                            allow_nan=False))


def write_text(path, text):
    """Write ``text`` to ``path`` atomically (see the module docstring)."""
    _atomic_write(path, lambda f: f.write(text))


def write_dataframe(path, frame):
    """Write a pandas DataFrame as CSV atomically."""
    _atomic_write(path, lambda f: frame.to_csv(f, index=False))


def read_json(path):
    with open(path) as f:
        return json.load(f)
