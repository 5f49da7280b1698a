"""Shared helpers: the CLI binary (built by `cargo build --release`) to compare against."""

import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def cli_path():
    exe = os.environ.get("HELISWIM_BIN", str(ROOT / "target" / "release" / "heliswim"))
    if not pathlib.Path(exe).exists():
        pytest.skip(f"CLI binary {exe} not built (cargo build --release)")
    return exe


def cli(*args, check=True):
    """Run the CLI; return the parsed JSON of stdout."""
    out = subprocess.run([cli_path(), *args], capture_output=True, text=True)
    if check and out.returncode != 0:
        raise AssertionError(f"heliswim {' '.join(args)} failed: {out.stderr}")
    return json.loads(out.stdout) if check else out


def assert_same_numbers(a, b, rel=1e-12, path="", skip=("source", "seconds")):
    """Every number in a equals the one in b to `rel` (relative, floor 1e-300);
    keys and nesting identical; keys in `skip` (timings, labels) not compared."""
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
