"""Bad input raises ConfigError naming the field (the CLI's message); the
interpreter survives every case."""

import math
import subprocess

import pytest

import heliswim as hs
from conftest import cli_path


def bad(**changes):
    cfg = hs.preset("e-coli-minicell")
    for key, value in changes.items():
        table, field = key.split("__")
        cfg[table][field] = value
    return cfg


@pytest.mark.parametrize(
    "cfg, field",
    [
        (bad(tail__radius=-1e-8), "tail.radius"),
        (bad(body__shape="cube"), "shape"),
        (bad(actuation__frequency=math.nan), "actuation.frequency"),
        (bad(tail__colour="red"), "colour"),
        (bad(fluid__viscosity="water"), "viscosity"),
        (bad(model__dofs="tx,bogus"), "model.dofs"),
    ],
)
def test_config_error_names_the_field(cfg, field):
    with pytest.raises(hs.ConfigError) as e:
        hs.rft(cfg)
    assert field in str(e.value)
    assert isinstance(e.value, ValueError)
    # Same one-line message as the CLI (through a TOML file of the same dict).
    assert "\n" not in str(e.value)


def test_same_message_as_cli(tmp_path):
    cfg = bad(tail__radius=-1e-8)
    p = tmp_path / "c.toml"
    p.write_text(hs.dumps(cfg))
    out = subprocess.run([cli_path(), "rft", "--config", str(p)], capture_output=True, text=True)
    assert out.returncode == 2
    with pytest.raises(hs.ConfigError) as e:
        hs.rft(cfg)
    assert out.stderr.strip() == f"error: {e.value}"


@pytest.mark.parametrize(
    "call, field",
    [
        (lambda: hs.rft("no-such-bug"), "no-such-bug"),
        (lambda: hs.rft(42), "cfg"),
        (lambda: hs.rft("e-coli-minicell", phases=0), "`phases`"),
        (lambda: hs.trajectory("e-coli-minicell", periods=10**9, samples_per_period=10**9), "`periods`"),
        (lambda: hs.resistance("e-coli-minicell", part="wing"), "part"),
        (lambda: hs.resistance("e-coli-minicell", model="cfd"), "model"),
        (lambda: hs.Model("e-coli-minicell", kind="magic"), "kind"),
        (lambda: hs.Model("e-coli-minicell").velocity(math.inf), "phase"),
        (lambda: hs.sweep("e-coli-minicell", vary={"tail.amplitude": []}), "tail.amplitude"),
        (lambda: hs.sweep("e-coli-minicell", vary={"tail.nonsense": [1.0]}), "nonsense"),
        (lambda: hs.loads("[fluid]\nviscosity = 'x'"), "viscosity"),
        (lambda: hs.bem("e-coli-minicell", mesh=-1.0), "mesh.refine"),
        (lambda: hs.bem("base-case", solver="magic"), "solver"),
        (lambda: hs.calibrate(hs.preset("base-case")), "`observed_speed`"),
    ],
)
def test_bad_calls(call, field):
    with pytest.raises(hs.ConfigError) as e:
        call()
    assert field in str(e.value)


def test_an_impossible_sweep_case_is_a_failed_row():
    # One negative amplitude among good ones: that row fails with the
    # message naming the key, the others are computed (issue #32).
    r = hs.sweep("e-coli-minicell", vary={"tail.amplitude": [1e-7, -1e-7, 2e-7]})
    assert list(r["status"]) == ["ok", "failed", "ok"]
    assert "tail.amplitude" in r["error"][1]
    assert r["mean_velocity_x"][0] < 0 and r["mean_velocity_x"][2] < 0


def test_interpreter_survives_and_still_works():
    for _ in range(3):
        with pytest.raises(hs.ConfigError):
            hs.rft(bad(tail__radius=-1.0))
    assert hs.rft("e-coli-minicell")["mean_velocity"][0] < 0


def test_dict_errors_name_the_key_without_line_numbers():
    # Issue #32: errors from a dict cited lines of an internal TOML text.
    cfg = hs.preset("base-case")
    cfg["tail"]["wavelength"] = None
    with pytest.raises(hs.ConfigError, match="`tail.wavelength`: missing key") as e:
        hs.rft(cfg)
    assert "line" not in str(e.value)
    cfg = hs.preset("base-case")
    cfg["tial"] = cfg.pop("tail")
    with pytest.raises(hs.ConfigError, match="did you mean `tail`"):
        hs.rft(cfg)
    cfg = hs.preset("base-case")
    cfg["tail"]["amplitude"] = "wide"
    with pytest.raises(hs.ConfigError, match="`tail.amplitude`: .*expected a number"):
        hs.rft(cfg)


def test_a_path_is_pointed_to_load():
    with pytest.raises(hs.ConfigError, match=r"heliswim.load\("):
        hs.rft("mine.toml")


def test_numpy_values_in_a_config():
    import numpy as np

    cfg = hs.preset("base-case")
    cfg["tail"]["amplitude"] = np.float64(0.1)
    cfg["model"]["upsilon_t"] = np.ones(3)
    assert hs.rft(cfg)["mean_velocity"][0] == hs.rft("base-case")["mean_velocity"][0]
