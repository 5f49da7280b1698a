"""heliswim.flow: arrays in and out, equal to the CLI's numbers, inside
points as NaN rows, bad input as ConfigError."""

import numpy as np
import pytest

import heliswim as hs
from conftest import assert_same_numbers, cli


def test_flow_equals_cli_and_marks_inside_points(tmp_path):
    pts = np.array([[0.0, 0.0, 0.0], [0.0, 0.8, 0.0], [0.0, 50.0, 0.0]])
    d = hs.flow("base-case", pts, phase=0.3, free_space=True)
    assert d["velocity"].shape == (3, 3) and d["points"].shape == (3, 3)
    assert np.all(np.isnan(d["velocity"][0])) and d["inside"] == ["body", None, None]
    csv = tmp_path / "p.csv"
    csv.write_text("x,y,z\n" + "\n".join(",".join(str(v) for v in p) for p in pts) + "\n")
    c = cli("flow", "--preset", "base-case", "--free-space", "--phase", "0.3", "--points", str(csv), "--json")
    for k in (1, 2):
        assert_same_numbers(list(d["velocity"][k]), c["velocity"][k], rel=1e-12)
    # The swimmer frame subtracts the body's translation.
    s = hs.flow("base-case", pts, phase=0.3, free_space=True, frame="swimmer")
    np.testing.assert_allclose(s["velocity"][2], d["velocity"][2] - np.array(d["body_velocity"]), rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(points=np.zeros((2, 2))), "points"),
        (dict(points=np.zeros((1, 3)), frame="body"), "frame"),
        (dict(points=np.zeros((0, 3))), "--points"),
        (dict(points=np.array([[np.nan, 0.0, 0.0]])), "--points (row 1)"),
    ],
)
def test_flow_bad_input(kwargs, field):
    with pytest.raises(hs.ConfigError) as e:
        hs.flow("base-case", **kwargs)
    assert field in str(e.value)
