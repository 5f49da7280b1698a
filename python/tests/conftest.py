"""Shared helpers: the CLI binary (built by `cargo test --release`, see scripts/check-features) to compare against."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    exe = os.environ.get("HELISWIM_BIN", str(ROOT / "target" / "release" / "heliswim"))
    if not pathlib.Path(exe).exists():
        message = f"CLI binary {exe} not built (cargo test --release --no-run)"
        # In CI (scripts/test-all builds it first) a missing binary is a
        # failure, never a silently skipped half of the suite.
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return exe


def cli(*args, check=True):
    """Run the CLI; return the parsed JSON of stdout."""
    out = subprocess.run([cli_path(), *args], capture_output=True, text=True)
    if check and out.returncode != 0:
        raise AssertionError(f"heliswim {' '.join(args)} failed: {out.stderr}")
    return json.loads(out.stdout) if check else out


def _numeric(b):
    """Whether a JSON value is a non-empty rectangular list of numbers."""
    if not isinstance(b, list) or not b:
        return False
    try:
        arr = np.asarray(b)
    except ValueError:  # ragged
        return False
    return arr.dtype.kind in "if"


def assert_same_numbers(a, b, rel=1e-12, path="", skip=("source", "seconds")):
    """Every number in a (a Python report) equals the one in b (the CLI's
    JSON) to `rel` (relative, floor 1e-300); keys and nesting identical;
    every numeric list of the JSON is a float64 ndarray of the same shape in
    the report; keys in `skip` (timings, labels) not compared."""
    if isinstance(b, np.ndarray):
        b = b.tolist()
    if _numeric(b):
        assert isinstance(a, np.ndarray) and a.dtype == np.float64, f"{path}: {type(a).__name__}, not a float64 ndarray"
        want = np.asarray(b, dtype=float)
        assert a.shape == want.shape, f"{path}: shape {a.shape} vs {want.shape}"
        scale = np.maximum(np.maximum(np.abs(a), np.abs(want)), 1e-300)
        assert np.all(np.abs(a - want) <= rel * scale), f"{path}: {a} vs {want}"
        return
    if isinstance(a, dict):
        assert isinstance(b, dict) and set(a) == set(b), f"{path}: keys {sorted(a)} vs {sorted(b)}"
        for k in a:
            if k not in skip:
                assert_same_numbers(a[k], b[k], rel, f"{path}.{k}", skip)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), f"{path}: lengths differ"
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same_numbers(x, y, rel, f"{path}[{i}]", skip)
    elif isinstance(a, bool) or a is None or isinstance(a, str):
        assert a == b, f"{path}: {a!r} vs {b!r}"
    else:
        assert abs(a - b) <= rel * max(abs(a), abs(b), 1e-300), f"{path}: {a} vs {b}"
