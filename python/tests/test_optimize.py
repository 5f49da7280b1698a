"""heliswim.optimize_body: the least-drag body search through Python equals
the CLI's, returns the profile as an array, refuses bad settings."""

import numpy as np
import pytest

import heliswim as hs
from conftest import cli


def test_optimize_body_small_search_equals_cli(tmp_path):
    # One mode (a one-parameter family from the sphere), 6 nodes per panel and
    # few iterations: a cheap search, compared number for number with the CLI.
    d = hs.optimize_body(modes=1, nodes=6, max_iterations=12, plot=tmp_path / "b.svg")
    c = cli("optimize-body", "--modes", "1", "--nodes", "6", "--max-iterations", "12", "--json")
    assert d["profile"].shape[1] == 2 and d["profile"].shape[0] >= 100
    assert d["drag_ratio"] == pytest.approx(c["drag_ratio"], rel=1e-12)
    assert d["modes"] == pytest.approx(c["modes"], rel=1e-12)
    # The search starts at the sphere (ratio 1 up to the solver's error,
    # ~1e-9) and can only go down.
    assert d["drag_ratio"] < d["sphere_check"]
    # The profile closes at both poles with the sphere's volume (π/6).
    assert d["profile"][0, 1] == 0.0 and d["profile"][-1, 1] == 0.0
    x, r = d["profile"][:, 0], d["profile"][:, 1]
    v = np.trapezoid(np.pi * r**2, x) if hasattr(np, "trapezoid") else np.trapz(np.pi * r**2, x)
    assert v == pytest.approx(np.pi / 6, rel=2e-3)  # trapezoid on 161 knots
    assert (tmp_path / "b.svg").read_text().count("optimum") >= 1


@pytest.mark.parametrize(
    "kwargs, field",
    [(dict(modes=0), "`modes`"), (dict(nodes=2), "`nodes`"), (dict(nodes=50), "`nodes`"), (dict(max_iterations=0), "`max_iterations`")],
)
def test_optimize_body_bad_settings(kwargs, field):
    with pytest.raises(hs.ConfigError) as e:
        hs.optimize_body(**kwargs)
    assert field in str(e.value)
