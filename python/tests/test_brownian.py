"""Brownian ensembles from Python: numpy arrays of the samples, the
statistics recomputed from them, the CLI's numbers, and ConfigError for bad
input. (The physics is validated against exact results in tests/brownian.rs.)"""

import copy
import math

import numpy as np
import pytest

import heliswim as hs
from conftest import cli


def sphere(kT=1.0, **thermal):
    """A dimensionless sphere of radius 1 in a fluid of viscosity 1."""
    cfg = hs.preset("base-case")
    cfg.pop("channel")
    cfg["body"] = {"shape": "sphere", "diameter": 2.0}
    cfg["model"]["dofs"] = "6"
    cfg["thermal"] = {"kT": kT, **thermal}
    return cfg


def test_arrays_and_statistics():
    r = hs.brownian(sphere(), part="body", trajectories=64, samples=40, seed=4)
    n_t = 41
    assert r["t"].shape == (n_t,)
    assert r["position"].shape == (64, n_t, 3)
    assert r["quaternion"].shape == (64, n_t, 4)
    # Unit quaternions, every trajectory from the origin, aligned.
    assert np.allclose(np.linalg.norm(r["quaternion"], axis=2), 1.0, atol=1e-12)
    assert np.all(r["position"][:, 0, :] == 0.0)
    assert np.all(r["quaternion"][:, 0, :] == [1.0, 0.0, 0.0, 0.0])
    # The statistics from the arrays are the report's, bit for bit.
    s = hs.brownian_statistics(r)
    for key in ("lag", "msd", "orientation_correlation"):
        assert np.array_equal(s[key], r[key])
    assert s["rotational_diffusion"] == r["rotational_diffusion"]
    # MSD at the first lag recomputed here with numpy (all time origins).
    p = r["position"]
    d = p[:, 1:, :] - p[:, :-1, :]
    assert math.isclose(s["msd"][0], np.mean(np.sum(d * d, axis=2)), rel_tol=1e-12)


def test_statistics_of_straight_lines():
    # Constant velocity 3 along the fixed axis: MSD = 9 τ², C = 1, speed 3.
    t = np.linspace(0.0, 2.0, 21)
    pos = np.zeros((2, 21, 3))
    pos[:, :, 0] = 3.0 * t
    quat = np.tile([1.0, 0.0, 0.0, 0.0], (2, 21, 1))
    s = hs.brownian_statistics(t, pos, quat)
    assert np.allclose(s["msd"], 9.0 * s["lag"] ** 2, rtol=1e-12)
    assert np.allclose(s["orientation_correlation"], 1.0)
    assert math.isclose(s["mean_speed"], 3.0, rel_tol=1e-12)


def test_same_numbers_as_the_cli(tmp_path):
    path = tmp_path / "sphere.toml"
    path.write_text(hs.dumps(sphere()))
    j = cli("brownian", "--config", str(path), "--part", "body", "--trajectories", "50", "--samples", "20", "--seed", "7", "--json")
    r = hs.brownian(sphere(), part="body", trajectories=50, samples=20, seed=7)
    assert np.array_equal(np.asarray(j["msd"]), r["msd"])
    assert j["translational_diffusion"] == r["translational_diffusion"]
    assert j["prediction"]["rotational_diffusion"] == r["prediction"]["rotational_diffusion"]


def test_seeds_reproduce():
    a = hs.brownian(sphere(), part="body", trajectories=8, samples=10, seed=1)
    b = hs.brownian(sphere(), part="body", trajectories=8, samples=10, seed=1)
    c = hs.brownian(sphere(), part="body", trajectories=8, samples=10, seed=2)
    assert np.array_equal(a["position"], b["position"])
    assert not np.array_equal(a["position"], c["position"])


@pytest.mark.parametrize(
    "change, kwargs, field",
    [
        (lambda c: c["thermal"].update(kT=-1.0), {}, "thermal.kT"),
        (lambda c: c["thermal"].update(temperature=300.0), {}, "thermal.kT"),
        (lambda c: c.pop("thermal"), {}, "thermal"),
        (lambda c: c["thermal"].update(tumble_rate=-2.0), {}, "thermal.tumble_rate"),
        (lambda c: None, {"trajectories": 0}, "trajectories"),
        (lambda c: None, {"duration": 1.0, "dt": 1.0}, "dt"),
        (lambda c: None, {"part": "flagellum"}, "part"),
        (lambda c: None, {"model": "cfd"}, "model"),
    ],
)
def test_bad_input_is_a_config_error(change, kwargs, field):
    cfg = copy.deepcopy(sphere())
    change(cfg)
    with pytest.raises(hs.ConfigError, match=f"`{field}`"):
        hs.brownian(cfg, **{"samples": 10, **kwargs})


def test_a_temperature_needs_si_numbers():
    cfg = sphere()
    cfg["thermal"] = {"temperature": 300.0}
    with pytest.raises(hs.ConfigError, match="dimensionless"):
        hs.brownian(cfg)


def test_too_many_samples_is_a_resource_error():
    with pytest.raises(hs.ResourceError, match="trajectories"):
        hs.brownian(sphere(), trajectories=50_000_000, samples=5_000_000, duration=1.0)


def test_statistics_reject_bad_shapes():
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(hs.ConfigError, match="`position`"):
        hs.brownian_statistics(t, np.zeros((2, 4, 3)), np.zeros((2, 5, 4)))
    with pytest.raises(hs.ConfigError, match="`quaternion`"):
        hs.brownian_statistics(t, np.zeros((2, 5, 3)), np.zeros((3, 5, 4)))
    with pytest.raises(hs.ConfigError, match="`position`"):
        hs.brownian_statistics(t)
