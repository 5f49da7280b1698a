"""The Python front against the CLI's JSON and against exact results.

Equality with the CLI is asserted to 1e-12 relative: both fronts call the same
library function on the same config, so any difference beyond rounding would
mean the binding computes or converts something wrong.
"""

import csv
import math
import pathlib
import tomllib

import numpy as np
import pytest

import heliswim as hs
from conftest import assert_same_numbers, cli


def test_version_and_presets_match_cli():
    assert hs.__version__.count(".") == 2
    names = [p["name"] for p in cli("presets", "list", "--json")]
    assert hs.presets() == names
    assert "base-case" in names and len(names) >= 9


@pytest.mark.parametrize("name", ["e-coli-minicell", "c-crescentus", "base-case", "robot-tail-1"])
def test_preset_dict_is_the_toml_schema(name):
    cfg = hs.preset(name)
    out = cli_text("presets", "show", name)
    assert cfg == _strip_none(tomllib.loads(out))
    # Round trip dict -> TOML -> dict.
    assert hs.loads(hs.dumps(cfg)) == cfg


def cli_text(*args):
    import subprocess
    from conftest import cli_path

    return subprocess.run([cli_path(), *args], capture_output=True, text=True, check=True).stdout


def _strip_none(d):
    return {k: _strip_none(v) if isinstance(v, dict) else v for k, v in d.items() if v is not None}


def test_load_file(tmp_path):
    p = tmp_path / "c.toml"
    p.write_text(hs.dumps(hs.preset("e-coli-minicell")))
    assert hs.load(p) == hs.preset("e-coli-minicell")
    assert hs.load(str(p)) == hs.preset("e-coli-minicell")


@pytest.mark.parametrize("name", ["e-coli-minicell", "v-alginolyticus", "base-case", "robot-tail-2"])
def test_rft_equals_cli(name):
    py = hs.rft(name)
    assert_same_numbers(py, cli("rft", "--preset", name, "--json"))
    # A dict config gives the same numbers (no paper reference attached).
    d = hs.rft(hs.preset(name), phases=64)
    for k in ("mean_velocity", "mean_angular_velocity", "period", "motor_power_mean", "net_velocity_lab"):
        assert_same_numbers(d[k], py[k])


def test_calibrate_equals_cli():
    py = hs.calibrate("e-coli-minicell")
    assert_same_numbers(py, cli("calibrate", "--preset", "e-coli-minicell", "--json"))
    # The calibration reproduces its targets (tolerance 1e-10 relative on each).
    assert abs(py["speed"] / py["observed_speed"] - 1) < 1e-9
    d = hs.calibrate(hs.preset("e-coli-minicell"), observed_speed=14e-6, observed_rotation_hz=30.0)
    assert abs(d["rotation_hz"] / 30.0 - 1) < 1e-9


def test_trajectory_columns_match_csv_and_are_consistent(tmp_path):
    out = tmp_path / "t.csv"
    summary = cli("trajectory", "--preset", "e-coli-minicell", "--periods", "2",
                  "--samples-per-period", "16", "--out", str(out), "--json")
    tr = hs.trajectory("e-coli-minicell", periods=2, samples_per_period=16)
    with open(out) as f:
        rows = list(csv.DictReader(f))
    assert list(tr) == list(rows[0].keys())
    for k, v in tr.items():
        assert isinstance(v, np.ndarray) and v.dtype == np.float64 and v.shape == (33,)
        # The CSV holds 13 significant digits.
        want = np.array([float(r[k]) for r in rows])
        assert np.allclose(v, want, rtol=1e-11, atol=1e-11 * np.max(np.abs(want)) + 1e-300), k
    q = np.stack([tr["qw"], tr["qx"], tr["qy"], tr["qz"]])
    assert np.max(np.abs(np.linalg.norm(q, axis=0) - 1)) < 1e-12
    dt = np.diff(tr["t"])
    assert np.allclose(dt, dt[0], rtol=1e-12)
    # Mean lab velocity = end displacement / duration, as the JSON summary says.
    assert_same_numbers(np.array([tr["x"][-1], tr["y"][-1], tr["z"][-1]]), summary["final_position"])


def test_resistance_shapes_and_exact_sphere():
    cfg = hs.preset("e-coli-minicell")
    r = hs.resistance(cfg, model="rft")
    assert r.shape == (12, 12) and r.dtype == np.float64
    body = hs.resistance(cfg, part="body", model="rft")
    tail = hs.resistance(cfg, part="tail", model="rft")
    assert body.shape == (6, 6) and tail.shape == (6, 6)
    assert np.array_equal(body, r[:6, :6]) and np.array_equal(tail, r[6:, 6:])
    assert np.array_equal(r[:6, 6:], np.zeros((6, 6)))  # RFT: no body–tail coupling
    mu, d = cfg["fluid"]["viscosity"], cfg["body"]["diameter"]
    # Stokes: sphere translation 3πμD, rotation πμD³ (exact).
    assert np.allclose(np.diag(body), [3 * math.pi * mu * d] * 3 + [math.pi * mu * d**3] * 3, rtol=1e-14)
    # The tail block is symmetric positive definite (dissipation).
    assert np.allclose(tail, tail.T, rtol=0, atol=1e-14 * np.abs(tail).max())
    assert np.all(np.linalg.eigvalsh(tail) > 0)


def test_bem_resistance_of_the_body_equals_cli_and_stokes():
    cfg = hs.preset("e-coli-minicell")
    r = hs.resistance(cfg, part="body", model="bem")
    c = cli("resistance", "--preset", "e-coli-minicell", "--part", "body", "--json")
    assert np.allclose(r, np.array(c["matrix"]), rtol=1e-12, atol=0)
    mu, d = cfg["fluid"]["viscosity"], cfg["body"]["diameter"]
    # 320 curved panels: second-order discretisation error about 1e-3 (README's refinement study).
    assert abs(r[0, 0] / (3 * math.pi * mu * d) - 1) < 5e-3


def test_model_velocity_and_resistance():
    m = hs.Model("e-coli-minicell")
    assert m.kind == "rft"
    avg = hs.rft("e-coli-minicell")
    phases = np.linspace(0, 2 * np.pi, 17)
    v = np.array([m.velocity(p) for p in phases])
    assert v.shape == (17, 6) and v.dtype == np.float64
    # Rotation invariance of RFT with an axisymmetric body: U_x and Ω_x are the
    # same at every phase, hence equal to the period average.
    assert np.allclose(v[:, 0], avg["mean_velocity"][0], rtol=1e-12, atol=0)
    assert np.allclose(v[:, 3], avg["mean_angular_velocity"][0], rtol=1e-12, atol=0)
    # R(ψ) = Q R(0) Qᵀ with Q = diag(R_x(ψ) × 4), checked independently here.
    psi = 0.83
    c, s = math.cos(psi), math.sin(psi)
    rx = np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    q = np.kron(np.eye(4), rx)
    r0, r1 = m.resistance(0.0), m.resistance(psi)
    assert r1.shape == (12, 12)
    assert np.allclose(r1, q @ r0 @ q.T, rtol=0, atol=1e-12 * np.abs(r0).max())
    # The improved model (eq. 19) from the same config with Table VI's φ.
    cfg = hs.preset("base-case")
    cfg["model"].update(kind="improved-rft", phase_angle_pi=1.17, upsilon_t=[2.2, 0.56, 0.56])
    mi = hs.Model(cfg)
    assert mi.kind == "improved-rft"
    b = mi.resistance(0.0)[:3, :3]
    d = 3 * math.pi * cfg["fluid"]["viscosity"]
    phi = 1.17 * math.pi
    assert np.allclose(b[1:, 1:], 0.56 * d * np.array([[math.cos(phi), math.sin(phi)], [-math.sin(phi), math.cos(phi)]]), rtol=1e-12)


def test_sweep_equals_cli(tmp_path):
    out = tmp_path / "s.csv"
    cli_text("sweep", "--preset", "e-coli-minicell", "--vary", "tail.amplitude=1e-7,1.5e-7,2e-7",
             "--vary", "actuation.frequency=50,100", "--out", str(out))
    with open(out) as f:
        rows = list(csv.DictReader(f))
    d = hs.sweep("e-coli-minicell", vary={"tail.amplitude": [1e-7, 1.5e-7, 2e-7], "actuation.frequency": [50, 100]})
    assert len(rows) == 6
    assert list(d) == [k for k in rows[0] if k != "case"]
    assert list(d["status"]) == [r["status"] for r in rows] == ["ok"] * 6
    assert list(d["error"]) == [""] * 6
    for k, v in d.items():
        if k in ("status", "error"):
            continue
        assert v.shape == (6,) and v.dtype == np.float64
        want = np.array([float(r[k]) for r in rows])
        assert np.allclose(v, want, rtol=1e-12, atol=0), k
    # Swimming speed is proportional to the frequency (Stokes flow is linear).
    assert np.allclose(d["mean_velocity_x"][1::2], 2 * d["mean_velocity_x"][0::2], rtol=1e-12)


def test_bem_and_hi_equal_cli(tmp_path):
    """A coarse free-space minicell (6,786 unknowns, ~3 s per solve)."""
    cfg = hs.preset("e-coli-minicell")
    b = hs.bem(cfg, mesh=0.75)
    c = cli("bem", "--preset", "e-coli-minicell", "--mesh", "0.75", "--json")
    for k in ("mean_velocity", "mean_angular_velocity", "period", "motor_power_mean", "unknowns", "panels"):
        assert_same_numbers(b[k], c[k], rel=1e-10)
    cfg["mesh"] = {"refine": 0.75}
    h = hs.hi(cfg, quick=True)
    p = tmp_path / "c.toml"
    p.write_text(hs.dumps(cfg))
    ch = cli("hi", "--config", str(p), "--quick", "--json")
    assert_same_numbers(h, ch, rel=1e-10)
    # The BEM swims faster than... no: the point here is only agreement of fronts;
    # physical checks of HI are in the Rust suite (tests/bem.rs).
    assert h["channel"] is None and h["unknowns"] == b["unknowns"]


def test_bem_solver_choice():
    """The fast solve (H-matrix + GMRES) against the dense LU on the base
    case in its channel: V_x within 1e-3 (measured 3e-5)."""
    d = hs.bem("base-case", solver="dense")
    h = hs.bem("base-case", solver="hmatrix")
    assert d["solver"] == "dense LU" and h["solver"] == "H-matrix + GMRES"
    assert "fast_solve" not in d and h["fast_solve"]["gmres"]["iterations"] > 0
    assert h["mean_velocity"][0] == pytest.approx(d["mean_velocity"][0], rel=1e-3)


def test_compare_equals_cli(tmp_path):
    cfg = hs.preset("e-coli-minicell")
    cfg["mesh"] = {"refine": 0.75}
    p = tmp_path / "c.toml"
    p.write_text(hs.dumps(cfg))
    py = hs.compare(cfg, periods=1)
    assert_same_numbers(py, cli("compare", "--config", str(p), "--periods", "1", "--json"), rel=1e-10)
    assert [r["model"] for r in py["runs"]] == ["classic RFT", "improved RFT (eq. 19)", "boundary integral"]


def test_help_shows_the_stub_docstrings():
    # Issue #32: help(hs.rft) was one line; the docs lived only in the .pyi.
    import ast
    import inspect
    import pathlib

    stub = pathlib.Path(hs.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text(encoding="utf-8"))
    docs = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef) and ast.get_docstring(node):
            docs.setdefault(node.name, ast.get_docstring(node))
    checked = 0
    for name in hs.__all__:
        f = getattr(hs, name)
        if inspect.isfunction(f):
            assert inspect.getdoc(f) == docs[name], name
            checked += 1
    assert checked >= 13  # rft, bem, brownian, ..., the Python-written ones
    assert "actuation frame" in inspect.getdoc(hs.rft)


def test_rft_and_bem_take_the_cli_overrides():
    base = hs.rft("e-coli-minicell")
    body = hs.rft("e-coli-minicell", frame="body")
    assert body["conventions"]["actuation_frame"] == "body"
    assert body["mean_velocity"][0] == base["other_frame"]["mean_velocity"][0]
    four = hs.rft("e-coli-minicell", dofs="4")
    assert four["conventions"]["dofs"] == "4"
    gh = hs.rft("e-coli-minicell", coefficients="gray-hancock")
    assert gh["mean_velocity"][0] != base["mean_velocity"][0]
    with pytest.raises(hs.ConfigError, match="`frame`"):
        hs.rft("e-coli-minicell", frame="world")
