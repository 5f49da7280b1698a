"""Error bars (``estimate_error=``, ``tol=``) from Python: the CLI's numbers,
as arrays, and the exact sphere within the estimate."""

import math

import numpy as np
import pytest

import heliswim as hs
from conftest import assert_same_numbers, cli


def test_bem_estimate_error_is_the_cli_report_with_arrays():
    r = hs.bem("base-case", free_space=True, estimate_error=True)
    c = cli("bem", "--preset", "base-case", "--free-space", "--estimate-error", "--json")
    # The solves' timings differ between runs; every other number is equal.
    r.pop("solves"), c.pop("solves")
    assert_same_numbers(r, c)
    assert isinstance(r["error_estimate"]["mean_velocity"], np.ndarray)
    assert r["error_estimate"]["mean_velocity"].shape == (3,)
    assert r["converged"] is None


def test_resistance_tol_meets_the_exact_sphere():
    # The base case's body is a unit-diameter sphere in a fluid of viscosity
    # 100: translation 3πμD, rotation πμD³ (Stokes).
    r = hs.resistance("base-case", part="body", free_space=True, tol=1e-4)
    assert r["converged"] is True
    m, e = r["matrix"], r["error_estimate"]["matrix"]
    assert m.shape == (6, 6) and e.shape == (6, 6)
    mu = 100.0
    exact = np.array([3 * math.pi * mu] * 3 + [math.pi * mu] * 3)
    actual = np.abs(np.diag(m) - exact) / exact
    # The tolerance holds against the exact answer, and the estimate is
    # honest to the factor 2 on the rotation (the larger error).
    assert actual.max() <= 1e-4
    assert actual[3:].max() <= 2 * (np.diag(e)[3:] / exact[3:]).max()


def test_error_control_refusals_are_config_errors():
    with pytest.raises(hs.ConfigError, match="tol"):
        hs.bem("base-case", tol=0.0)
    with pytest.raises(hs.ConfigError, match="estimate_error"):
        hs.bem("base-case", time_stepping=True, estimate_error=True)
    with pytest.raises(hs.ConfigError, match="tol"):
        hs.resistance("base-case", model="rft", tol=1e-3)


def test_flow_error_bars_are_arrays_with_nan_rows_inside():
    pts = np.array([[0.0, 1.5, 0.0], [0.0, 0.0, 0.0], [3.5, 0.0, 0.6]])
    d = hs.flow("base-case", pts, estimate_error=True)
    e = d["error_estimate"]["velocity"]
    assert e.shape == (3, 3)
    # The body centre is inside the body: no velocity, no error bar.
    assert np.isnan(d["velocity"][1]).all() and np.isnan(e[1]).all()
    # Elsewhere positive and a small fraction of the velocity.
    for i in (0, 2):
        err, v = np.linalg.norm(e[i]), np.linalg.norm(d["velocity"][i])
        assert 0 < err < 0.05 * v
    # The CLI's numbers (the same library call), row by row.
    c = cli_flow_json(pts)
    for i in (0, 2):
        assert np.allclose(d["velocity"][i], c["velocity"][i], rtol=1e-12, atol=0)
        assert np.allclose(e[i], c["error_estimate"]["velocity"][i], rtol=1e-12, atol=0)
    assert c["velocity"][1] is None and c["error_estimate"]["velocity"][1] is None


def cli_flow_json(pts):
    import csv
    import tempfile

    with tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False) as f:
        w = csv.writer(f)
        w.writerow(["x", "y", "z"])
        w.writerows(pts.tolist())
    return cli("flow", "--preset", "base-case", "--points", f.name, "--estimate-error", "--json")


def test_sweep_error_columns_match_bem_and_rft_is_refused():
    d = hs.sweep("base-case", {"tail.amplitude": [0.1]}, model="bem", estimate_error=True)
    b = hs.bem("base-case", estimate_error=True)
    assert d["mean_velocity_error_x"][0] == pytest.approx(b["error_estimate"]["mean_velocity"][0], rel=1e-12)
    assert d["solves"][0] == 3
    with pytest.raises(hs.ConfigError, match="tol"):
        hs.sweep("base-case", {"tail.amplitude": [0.1]}, model="rft", tol=1e-3)
