"""The sweep on a dask cluster equals the local sweep, value for value."""

import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import heliswim as hs


@pytest.fixture(scope="module")
def client():
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        with Client(cluster) as c:
            yield c


def same(a, b):
    assert list(a) == list(b)
    for k in a:
        if a[k].dtype.kind == "f":
            # Same library, same inputs, one thread each: identical bits.
            assert np.array_equal(a[k], b[k], equal_nan=True), k
        else:
            assert list(a[k]) == list(b[k]), k


def test_rft_grid_on_the_cluster_equals_local(client):
    vary = {"tail.amplitude": [1e-7, 1.5e-7, 2e-7], "tail.wavelength": [1.5e-6, 2.3e-6, 3e-6]}
    local = hs.sweep("e-coli-minicell", vary)
    remote = hs.sweep("e-coli-minicell", vary, client=client)
    same(local, remote)
    assert remote["mean_velocity_x"].shape == (9,)
    assert list(remote["status"]) == ["ok"] * 9


def test_bem_grid_on_the_cluster_equals_local(client):
    cfg = hs.preset("base-case")
    vary = {"tail.amplitude": [0.08, 0.12]}
    same(hs.sweep(cfg, vary, model="bem"), hs.sweep(cfg, vary, model="bem", client=client))


def test_bad_input_fails_before_any_task(client):
    # A misspelled key or model is the whole sweep's error; an impossible
    # value is its case's failed row, as in the local sweep.
    with pytest.raises(hs.ConfigError) as e:
        hs.sweep("e-coli-minicell", {"tail.rampp": [0.5]}, client=client)
    assert "rampp" in str(e.value)
    vary = {"tail.ramp": [0.5, 1.5]}
    r = hs.sweep("e-coli-minicell", vary, client=client)
    assert list(r["status"]) == ["ok", "failed"] and "tail.ramp" in r["error"][1]
    same(r, hs.sweep("e-coli-minicell", vary))
    with pytest.raises(hs.ConfigError):
        hs.sweep("e-coli-minicell", {"tail.amplitude": [1e-7]}, model="magic", client=client)
