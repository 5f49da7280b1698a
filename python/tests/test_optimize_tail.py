"""heliswim.optimize_tail: the tail search through Python equals the CLI's,
returns the map as arrays, refuses bad settings with the option's name."""

import numpy as np
import pytest

import heliswim as hs
from conftest import cli


def test_optimize_tail_equals_cli_and_maps(tmp_path):
    d = hs.optimize_tail("base-case", objective="efficiency", plot=tmp_path / "m.svg", map_points=5)
    c = cli("optimize-tail", "--preset", "base-case", "--objective", "efficiency", "--json")
    for k in ("amplitude", "wavelength"):
        assert d["optimum"][k] == pytest.approx(c["optimum"][k], rel=1e-12)
    assert d["objective"] == pytest.approx(c["objective"], rel=1e-12)
    # The pitch angle is atan(2πB/λ) of the optimum.
    b, lam = d["optimum"]["amplitude"], d["optimum"]["wavelength"]
    assert d["pitch_angle_deg"] == pytest.approx(np.degrees(np.arctan(2 * np.pi * b / lam)), rel=1e-12)
    m = d["map"]
    assert m["values"].shape == (5, 5) and m["x"].shape == (5,)
    # No grid point beats the optimum (the map spans half to twice it).
    assert np.nanmax(m["values"]) <= d["objective"] * (1 + 1e-12)
    assert (tmp_path / "m.svg").exists()


@pytest.mark.parametrize(
    "kwargs, field",
    [(dict(objective="fast"), "objective"), (dict(vary=["pitch"]), "vary"), (dict(fix="none"), "fix"), (dict(model="sbt"), "`model`")],
)
def test_optimize_tail_bad_settings(kwargs, field):
    with pytest.raises(hs.ConfigError) as e:
        hs.optimize_tail("base-case", **kwargs)
    assert field in str(e.value)
