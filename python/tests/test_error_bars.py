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
