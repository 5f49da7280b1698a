"""Reports as numpy arrays, vectorised Model calls, hs.resistance at a
phase, the exception classes, and one stop flag per call."""

import math
import signal
import threading
import time
import _thread

import numpy as np
import pytest

import heliswim as hs


def numeric_lists(x, path=""):
    """Paths of every list of numbers left in a report (there should be none)."""
    out = []
    if isinstance(x, dict):
        for k, v in x.items():
            out += numeric_lists(v, f"{path}.{k}")
    elif isinstance(x, (list, tuple)):
        if x and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in x):
            out.append(path)
        for i, v in enumerate(x):
            out += numeric_lists(v, f"{path}[{i}]")
    elif isinstance(x, np.ndarray):
        assert x.dtype == np.float64, path
    return out


def test_every_vector_in_a_report_is_a_float64_ndarray():
    coarse = hs.preset("base-case")
    coarse["mesh"] = {"refine": 0.75}
    reports = {
        "rft": hs.rft("e-coli-minicell"),
        "calibrate": hs.calibrate("e-coli-minicell"),
        "bem": hs.bem(coarse, free_space=True),
        "hi": hs.hi(coarse, quick=True, samples=16),
    }
    for name, r in reports.items():
        assert numeric_lists(r) == [], name
        assert isinstance(r["source"], str)
    r = reports["rft"]
    assert r["mean_velocity"].shape == (3,) and isinstance(r["period"], float)
    assert isinstance(reports["bem"]["unknowns"], int)


@pytest.mark.parametrize(
    "cfg, kind",
    [("e-coli-minicell", None), ("base-case", "rft")],
)
def test_vectorised_velocity_equals_the_scalar_calls(cfg, kind):
    m = hs.Model(cfg, kind=kind)
    phases = np.linspace(-3.0, 9.0, 41)
    v = m.velocity(phases)
    assert v.shape == (41, 6) and v.dtype == np.float64
    one = np.array([m.velocity(float(p)) for p in phases])
    # Same code per phase: equal to 1e-14 of the largest component.
    assert np.max(np.abs(v - one)) <= 1e-14 * np.abs(one).max()
    assert m.velocity(0.5).shape == (6,) and m.velocity(np.float64(0.5)).shape == (6,)
    assert m.velocity(np.array(0.5)).shape == (6,) and m.velocity([0.5]).shape == (1, 6)
    r = m.resistance(phases[:7])
    assert r.shape == (7, 12, 12)
    for k in range(7):
        assert np.max(np.abs(r[k] - m.resistance(float(phases[k])))) <= 1e-14 * np.abs(r[k]).max()


def test_velocity_without_the_symmetry_shortcut_is_vectorised_too():
    # A DOF mask that the axial rotation does not preserve (ty free, tz
    # frozen): every phase is its own force-free solve, run in parallel.
    cfg = hs.preset("e-coli-minicell")
    cfg["model"]["dofs"] = "tx,ty,rx"
    m = hs.Model(cfg)
    phases = np.linspace(0.0, 2 * np.pi, 25)
    v = m.velocity(phases)
    one = np.array([m.velocity(float(p)) for p in phases])
    assert np.max(np.abs(v - one)) <= 1e-14 * np.abs(one).max()
    # Frozen components are zero.
    assert np.all(v[:, [2, 4, 5]] == 0.0)


def test_bad_phases():
    m = hs.Model("e-coli-minicell")
    for bad, field in [([0.0, math.nan], "phase[1]"), (np.zeros((2, 2)), "phase"), ("x", "phase")]:
        with pytest.raises(hs.ConfigError) as e:
            m.velocity(bad)
        assert field in str(e.value)


def rx(psi):
    c, s = math.cos(psi), math.sin(psi)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@pytest.mark.parametrize("model, tol", [("rft", 1e-12), ("bem", 1e-9)])
def test_resistance_at_a_phase_is_the_turned_phase_zero_matrix(model, tol):
    # The tail turned by ψ about the axis is the tail at phase 0 seen in a
    # frame turned by -ψ: R(ψ) = Q R(0) Qᵀ with Q = diag(R_x(ψ), R_x(ψ)).
    # For the boundary integral the tail is meshed anew at ψ (the same mesh
    # turned), so the match is to the solver's roundoff, not exact.
    cfg = hs.preset("base-case")
    cfg.pop("channel")
    psi = 0.7
    r0 = hs.resistance(cfg, part="tail", model=model)
    r1 = hs.resistance(cfg, part="tail", model=model, phase=psi)
    q = np.kron(np.eye(2), rx(psi))
    assert np.max(np.abs(r1 - q @ r0 @ q.T)) <= tol * np.abs(r0).max()
    assert np.max(np.abs(r1 - r0)) > 1e-3 * np.abs(r0).max()  # it did turn


def test_exception_classes():
    assert issubclass(hs.ConfigError, hs.HeliswimError) and issubclass(hs.ConfigError, ValueError)
    assert issubclass(hs.ResourceError, hs.HeliswimError) and issubclass(hs.ResourceError, MemoryError)
    assert issubclass(hs.SolverError, hs.HeliswimError) and issubclass(hs.SolverError, RuntimeError)
    assert issubclass(hs.OutputError, hs.HeliswimError) and issubclass(hs.OutputError, OSError)


def test_a_mesh_far_beyond_memory_is_a_resource_error():
    with pytest.raises(hs.ResourceError) as e:
        hs.bem("base-case", mesh=60.0)
    assert "coarsen the mesh" in str(e.value)


def test_self_referencing_and_deep_dicts_are_config_errors():
    d = hs.preset("base-case")
    d["tail"]["self"] = d
    with pytest.raises(hs.ConfigError) as e:
        hs.rft(d)
    assert "tail.self" in str(e.value)
    deep = hs.preset("base-case")
    x = deep["model"]
    for _ in range(20):
        x["n"] = {}
        x = x["n"]
    with pytest.raises(hs.ConfigError) as e:
        hs.rft(deep)
    assert "model.n" in str(e.value)
    loop = [1.0]
    loop.append(loop)
    d = hs.preset("base-case")
    d["model"]["upsilon_t"] = loop
    with pytest.raises(hs.ConfigError):
        hs.rft(d)


def test_a_numpy_array_is_accepted_as_a_config_value():
    d = hs.preset("base-case")
    d["model"]["upsilon_t"] = np.array([1.0, 1.0, 1.0])
    assert hs.rft(d)["mean_velocity"][0] == hs.rft("base-case")["mean_velocity"][0]


def test_an_interrupt_stops_only_its_own_call():
    """Ctrl-C in the main thread stops the main thread's call; a call running
    at the same time in another thread finishes with the numbers it has alone."""
    amps = [0.05 + 0.15 * i / 11 for i in range(12)]
    alone = hs.sweep("base-case", vary={"tail.amplitude": amps}, model="bem")
    result = {}

    def other():
        result["r"] = hs.sweep("base-case", vary={"tail.amplitude": amps}, model="bem")

    t = threading.Thread(target=other)
    t.start()
    time.sleep(0.3)
    # `_thread.interrupt_main` does nothing unless Python handles SIGINT,
    # and Python installs its handler only if SIGINT is not ignored at
    # start-up: a job a shell starts in the background (`cmd &` without job
    # control, as CI runners do) has it ignored — which made this test fail
    # in CI as "the call returned" (15 s, every case ok). Install it as an
    # interactive session has it, for this test only.
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    start = time.perf_counter()
    returned = None
    try:
        threading.Timer(0.5, _thread.interrupt_main).start()
        try:
            r = hs.sweep("base-case", vary={"tail.amplitude": amps * 4}, model="bem")
            returned = (time.perf_counter() - start, set(r["status"]))
        except KeyboardInterrupt:
            pass
    finally:
        signal.signal(signal.SIGINT, previous)
    assert returned is None, f"the call returned after {returned[0]:.2f} s: status {returned[1]}"
    t.join()
    r = result["r"]
    assert list(r["status"]) == ["ok"] * 12
    np.testing.assert_array_equal(r["mean_velocity_x"], alone["mean_velocity_x"])
