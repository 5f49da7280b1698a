"""Two calls at once (the GIL released) keep their own parallelism."""

import threading

import numpy as np

import heliswim as hs


def test_a_sweep_beside_a_solve_changes_neither_and_leaves_the_process_as_it_was():
    width = hs.threads()
    assert width >= 1
    cfg = hs.preset("base-case")
    amps = [0.1, 0.14, 0.18, 0.22]
    alone_sweep = hs.sweep(cfg, vary={"tail.amplitude": amps}, model="bem")
    alone_bem = hs.bem(cfg)
    seen = []
    out = {}
    running = threading.Event()
    running.set()

    def sweep():
        out["sweep"] = hs.sweep(cfg, vary={"tail.amplitude": amps}, model="bem")
        running.clear()

    def watch():
        # Dense algebra started from this thread keeps the pool's width
        # while the sweep's cases run sequentially on their workers.
        while running.is_set():
            seen.append(hs.threads())
        out["bem"] = hs.bem(cfg)

    threads = [threading.Thread(target=sweep), threading.Thread(target=watch)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert seen and min(seen) == max(seen) == width
    assert hs.threads() == width
    # The same answers as alone (the same arithmetic: no state crossed over).
    for key in ("U", "Omega"):
        if key in alone_bem:
            np.testing.assert_array_equal(out["bem"][key], alone_bem[key])
    np.testing.assert_array_equal(out["sweep"]["status"], alone_sweep["status"])
    for key, col in alone_sweep.items():
        if isinstance(col, np.ndarray) and col.dtype.kind == "f":
            np.testing.assert_allclose(out["sweep"][key], col, rtol=1e-12, equal_nan=True)
