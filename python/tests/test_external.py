"""External loads from Python: a passive sphere sinking, the step-out
curve, steering and the U-turn (numbers against the same exact results as
the Rust tests, at coarser settings)."""

import math

import numpy as np
import pytest

import heliswim as hs


def sinking_sphere(rho=2650.0, a=1e-6):
    return {
        "units": "si",
        "fluid": {"viscosity": 1e-3, "density": 1000.0},
        "body": {"shape": "sphere", "diameter": 2 * a, "density": rho},
        "gravity": {"acceleration": [0.0, 0.0, -9.81]},
    }


def test_a_passive_sphere_sinks_at_stokes_velocity():
    a, rho = 1e-6, 2650.0
    t = hs.trajectory(sinking_sphere(rho, a), duration=2.0, samples=4)
    # Stokes: U = (ρ_s − ρ_f) g V / (6π μ a); RFT's sphere drag is exact.
    u = (rho - 1000.0) * 9.81 * (4 / 3 * math.pi * a**3) / (6 * math.pi * 1e-3 * a)
    assert t["z"][-1] == pytest.approx(-u * 2.0, rel=1e-10)
    assert isinstance(t["z"], np.ndarray)


def test_a_passive_body_needs_a_duration():
    with pytest.raises(hs.ConfigError, match="`duration`"):
        hs.trajectory(sinking_sphere())


def test_bad_loads_raise_config_error_naming_the_field():
    cfg = sinking_sphere()
    del cfg["fluid"]["density"]
    with pytest.raises(hs.ConfigError, match="fluid.density"):
        hs.trajectory(cfg, duration=1.0)
    with pytest.raises(hs.ConfigError, match="gravity"):
        hs.rft(sinking_sphere())


def spheroid(frequency=1.0):
    return {
        "units": "si",
        "fluid": {"viscosity": 1e-3},
        "body": {"shape": "spheroid", "length": 4e-6, "diameter": 1e-6},
        "magnet": {"moment": [0.0, 1e-15, 0.0]},
        "field": {
            "kind": "rotating",
            "strength": 1e-3,
            "frequency": frequency,
            "axis": [1.0, 0.0, 0.0],
        },
    }


def test_step_out_curve_is_arrays_and_follows_adler():
    r = hs.step_out(spheroid(), points=5, rtol=1e-5)
    c = r["curve"]
    f, fso = c["frequency"], r["step_out_frequency"]
    assert isinstance(f, np.ndarray) and c["synchronous"].dtype == bool
    # Closed form m B / (2π ζ): the estimate is exact for this body.
    assert fso == pytest.approx(r["estimate"], rel=1e-5)
    slip = f > fso
    expected = np.where(slip, f - np.sqrt(np.maximum(f**2 - fso**2, 0.0)), f)
    np.testing.assert_allclose(c["rotation_hz"], expected, rtol=1e-4)
    np.testing.assert_array_equal(c["synchronous"], ~slip)


def test_steer_and_u_turn():
    abf = {
        "units": "dimensionless",
        "fluid": {"viscosity": 1.0},
        "body": {"shape": "sphere", "diameter": 1.0},
        "tail": {"amplitude": 0.3, "wavelength": 1.0, "length": 3.0, "radius": 0.05},
        "actuation": {"kind": "magnetic"},
        "magnet": {"moment": [0.0, 1.0, 0.0]},
        "field": {"kind": "rotating", "strength": 10.0, "frequency": 0.1, "axis": [1.0, 0.0, 0.0]},
    }
    s = hs.steer(abf, [0.01, 0.02, 0.0])
    assert np.linalg.norm(s["axis"]) == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(s["achieved_velocity"], [0.01, 0.02, 0.0], atol=1e-4)
    with pytest.raises(hs.ConfigError, match="step-out"):
        hs.steer(abf, [1.0, 0.0, 0.0])
    u = hs.u_turn("magnetotactic", samples=1000)
    assert u["path"].shape[1] == 3
    assert u["time"] == pytest.approx(u["predicted_time"], rel=1e-2)
    assert u["diameter"] == pytest.approx(u["predicted_diameter"], rel=1e-2)
