"""Wall-clock time of a 100-case RFT grid and a 16-case boundary-integral grid,
locally (cases in parallel on this machine) and on a 2-worker dask LocalCluster
(one thread per worker, separate processes), and the overhead per case.

Run: python python/bench/sweep_dask.py
"""

import platform
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import heliswim as hs


def timed(f):
    t0 = time.perf_counter()
    r = f()
    return r, time.perf_counter() - t0


def main():
    rft_vary = {
        "tail.amplitude": list(np.linspace(1e-7, 2.5e-7, 10)),
        "tail.wavelength": list(np.linspace(1.5e-6, 3e-6, 10)),
    }
    bem_vary = {"tail.amplitude": list(np.linspace(0.06, 0.15, 16))}
    bem_cfg = hs.preset("base-case")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cl:
        with Client(cl) as client:
            hs.sweep("e-coli-minicell", {"tail.amplitude": [1e-7]}, client=client)  # warm the workers
            rows = []
            for name, cfg, vary, model, n in [
                ("RFT", "e-coli-minicell", rft_vary, "rft", 100),
                ("BEM", bem_cfg, bem_vary, "bem", 16),
            ]:
                local, t_local = timed(lambda: hs.sweep(cfg, vary, model=model))
                remote, t_dask = timed(lambda: hs.sweep(cfg, vary, model=model, client=client))
                assert all(np.array_equal(local[k], remote[k]) for k in local if local[k].dtype.kind == "f")
                rows.append((name, n, t_local, t_dask, (t_dask - t_local) / n))
    print(f"machine: {platform.machine()}, {platform.python_version()}")
    print("| grid | cases | local | dask, 2 workers | overhead per case |")
    print("|---|---|---|---|---|")
    for name, n, a, b, o in rows:
        print(f"| {name} | {n} | {a:.3f} s | {b:.3f} s | {o * 1e3:.1f} ms |")


if __name__ == "__main__":
    main()
