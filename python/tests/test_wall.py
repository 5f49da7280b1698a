"""A plane wall: the same numbers as the CLI, the exact sphere–wall drag, clear errors."""

import copy
import math

import numpy as np
import pytest

import heliswim as hs
from conftest import cli


def test_body_above_a_wall_equals_cli_and_brenner():
    cfg = hs.preset("base-case-near-wall")
    r = hs.resistance(cfg, part="body", model="bem")
    c = cli("resistance", "--preset", "base-case-near-wall", "--part", "body", "--json")
    assert np.allclose(r, np.array(c["matrix"]), rtol=1e-12, atol=0)
    # Sphere (a = 0.5, μ = 100) at h/a = 2 moving toward the wall: Brenner's
    # λ = 2.125536 (hydro::exact, series to round-off); 320 panels: 0.5 %.
    mu, a = cfg["fluid"]["viscosity"], 0.5 * cfg["body"]["diameter"]
    assert abs(r[2, 2] / (6 * math.pi * mu * a * 2.125536) - 1) < 5e-3
    # The wall couples translation along x with rotation about y (rolling sense).
    assert r[4, 0] < 0 and np.allclose(r, r.T, atol=1e-3 * np.abs(r).max())


def test_time_stepping_near_a_wall_equals_cli():
    """Coarse mesh (0.8), two periods: ~1 min."""
    cfg = hs.preset("base-case-near-wall")
    b = hs.bem(cfg, mesh=0.8, time_stepping=True, periods=2)
    c = cli("bem", "--preset", "base-case-near-wall", "--mesh", "0.8", "--time-stepping", "--periods", "2", "--json")
    for k in ("final_position", "mean_velocity", "unknowns", "samples"):
        assert np.allclose(b[k], c[k], rtol=1e-12, atol=0), k
    w = b["wall"]
    assert w["circling"] == "clockwise" and w["turning_rate"] < 0
    assert w["distance_initial"] == 1.0 and w["distance_min"] <= w["distance_final"] + 1e-15
    # The radius against the chord of the run's own end point: on a circle of
    # radius R turned by Δθ the chord is 2 R sin(|Δθ|/2) (the wall is z = -1,
    # so the chord is the end position's (x, y); whole periods, so the wobble
    # within a period drops out). Measured agreement 1.9e-5; bar 1e-3.
    turned = w["turning_rate"] * b["duration"]
    chord = math.hypot(b["final_position"][0], b["final_position"][1])
    assert w["radius_of_curvature"] == pytest.approx(chord / (2 * math.sin(abs(turned) / 2)), rel=1e-3)
    # Every stage solved in mixed precision, none fell back, fewer LUs than stages.
    ls = b["linear_solves"]
    counts = ("method", "solves", "preconditioners_built", "gmres_steps", "fallbacks")
    assert ls["method"] == "mixed" and ls["fallbacks"] == 0
    assert all(ls[k] == c["linear_solves"][k] for k in counts)
    # One solve per integrator evaluation and per interpolated sample, at most.
    assert 0 < ls["preconditioners_built"] < ls["solves"] <= b["evaluations"] + b["samples"]


@pytest.mark.parametrize(
    "change, field",
    [
        (lambda c: c["wall"].update(normal=[0.0, 0.0, 0.0]), "wall.normal"),
        (lambda c: c["wall"].update(distance=0.3), "wall.distance"),
        (lambda c: c.update(channel={"diameter": 10.0, "length": 10.0}), "wall"),
    ],
)
def test_bad_walls(change, field):
    cfg = copy.deepcopy(hs.preset("base-case-near-wall"))
    change(cfg)
    with pytest.raises(hs.ConfigError, match=f"`{field}`|{field}"):
        hs.resistance(cfg, part="body", model="bem")


def test_one_solve_model_refuses_a_wall():
    with pytest.raises(hs.ConfigError, match="time-stepping"):
        hs.bem(hs.preset("base-case-near-wall"))
