"""The wall table from Python: a file numpy opens, the same bytes as the CLI,
the table model's trajectory with its wall block, a dask build equal to the
local one, clear errors."""

import copy
import json

import numpy as np
import pytest

import heliswim as hs
from conftest import cli

# A coarse swimmer and grid: a few seconds per build (the physics of the
# default table is in the README's validation, by `heliswim wall-table validate`).
SMALL = dict(heights=7, top=2.5, pitch_max=0.12, pitches=5, rolls=6, held_out=4)
# The builder's smallest grid, for the tests of bytes (CLI, dask): what they
# check does not depend on the grid's size.
TINY = dict(SMALL, heights=5, rolls=3, held_out=2)


def coarse():
    cfg = hs.preset("base-case-near-wall")
    cfg.setdefault("mesh", {})["refine"] = 0.75
    return cfg


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    out = tmp_path_factory.mktemp("wt") / "t.npz"
    r = hs.wall_table(coarse(), out=str(out), **SMALL)
    return out, r


@pytest.fixture(scope="module")
def tiny(tmp_path_factory):
    out = tmp_path_factory.mktemp("wt-tiny") / "t.npz"
    hs.wall_table(coarse(), out=str(out), **TINY)
    return out


def test_the_file_opens_in_numpy_and_matches_the_report(table):
    out, r = table
    t = np.load(out)
    assert t["resistance"].shape == (7, 5, 6, 12, 12)
    meta = json.loads(bytes(t["metadata"]))
    assert meta["fingerprint"] == r["fingerprint"] and meta["format"] == "heliswim-wall-table"
    adm = t["admissible"].astype(bool)
    assert adm.sum() == r["grid"]["admissible"]
    # NaN exactly at the nodes not solved; R/μ symmetric (Lorentz reciprocity)
    # to the solver's accuracy where solved.
    assert np.isnan(t["resistance"][~adm]).all() and np.isfinite(t["resistance"][adm]).all()
    R = t["resistance"][adm]
    asym = np.abs(R - np.swapaxes(R, -1, -2)).max() / np.abs(R).max()
    assert asym < 5e-3, asym
    assert np.allclose(t["rolls"], 2 * np.pi * np.arange(6) / 6)
    assert t["held_out_errors"].shape == (4, 2)
    assert r["error_estimate"]["velocity"] == t["held_out_errors"][:, 0].max()


def test_cli_writes_the_same_bytes(tiny, tmp_path):
    out = tiny
    cfg_path = tmp_path / "c.toml"
    cfg_path.write_text(hs.dumps(coarse()))
    other = tmp_path / "cli.npz"
    flags = []
    for k, v in TINY.items():
        flags += [f"--{k.replace('_', '-')}", str(v)]
    cli("wall-table", "build", "--config", str(cfg_path), "--out", str(other), *flags, "--json")
    assert other.read_bytes() == out.read_bytes()


def test_trajectory_with_the_table_has_the_wall_block(table):
    out, _ = table
    cfg = coarse()
    cfg["model"]["kind"] = "wall-table"
    cfg["model"]["table"] = str(out)
    d = hs.trajectory(cfg, periods=3, samples_per_period=16, rtol=1e-7, atol=1e-10)
    assert d["t"].shape == (49,) and "stopped" not in d
    w = d["wall"]
    # Drawn toward the wall and circling clockwise seen from the fluid side,
    # as the direct time stepping of this preset (README).
    assert w["drift_velocity"] < 0 and w["circling"] == "clockwise", w
    assert w["distance_min"] < w["distance_initial"]
    assert len(w["heading_per_period"]) == 3


def test_brownian_next_to_the_wall_gives_numpy_samples_and_fates(table):
    # hs.brownian with [wall] and the table: NaN samples after a walker
    # stops, one fate per walker, counts that add up, the same run twice.
    out, _ = table
    cfg = coarse()
    cfg["model"]["kind"] = "wall-table"
    cfg["model"]["table"] = str(out)
    cfg["thermal"] = {"kT": 1e-3, "seed": 3}
    r = hs.brownian(cfg, model="wall-table", trajectories=8, duration=20.0, samples=20)
    w = r["near_wall"]
    assert r["position"].shape == (8, 21, 3)
    assert len(w["fates"]) == 8
    assert w["running"] + w["escaped"] + w["reached_wall"] + w["pitch_range"] == 8
    for i, f in enumerate(w["fates"]):
        assert np.isfinite(r["position"][i, 0]).all()
        assert (f == "running") == bool(np.isfinite(r["position"][i, -1]).all())
    again = hs.brownian(cfg, model="wall-table", trajectories=8, duration=20.0, samples=20)
    assert np.array_equal(again["position"], r["position"], equal_nan=True)
    with pytest.raises(hs.ConfigError, match="model"):
        hs.brownian(cfg, model="rft", trajectories=8, duration=20.0)


def test_a_dask_build_equals_the_local_one(tiny, tmp_path):
    from dask.distributed import Client, LocalCluster

    out = tiny
    other = tmp_path / "dask.npz"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            r = hs.wall_table(coarse(), out=str(other), client=c, **TINY)
    assert r["kind"] == "table (merged)"
    assert other.read_bytes() == out.read_bytes()


def test_bad_inputs_are_config_errors(table, tmp_path):
    out, _ = table
    with pytest.raises(hs.ConfigError, match="`pitch_max`"):
        hs.wall_table(coarse(), out=str(tmp_path / "x.npz"), pitch_max=2.0)
    cfg = coarse()
    cfg["model"]["kind"] = "wall-table"
    with pytest.raises(hs.ConfigError, match="model.table"):
        hs.trajectory(cfg)
    cfg["model"]["table"] = str(out)
    cfg["tail"]["radius"] = 0.04
    with pytest.raises(hs.ConfigError, match="tail.radius"):
        hs.trajectory(cfg)
    cfg = copy.deepcopy(coarse())
    cfg["model"]["table"] = str(out)
    with pytest.raises(hs.ConfigError, match="only used with kind"):
        hs.trajectory(cfg)
