"""heliswim: kinematics of two-link helical micro/nano-swimmers.

Bacteria (E. coli, V. alginolyticus, C. crescentus) and the helical
microrobots built after them: a rigid axisymmetric body joined by a rotary
motor to a rigid helical tail. Resistive force theory (classic and improved
with the hydrodynamic-interaction coefficients of Tabak & Yesilyurt, IEEE
T-RO 2014) and a boundary-integral Stokes solver, from a Rust core.

Conventions (the same as the CLI's, see the crate docs):

* Swimmer frame: origin at the body centre, x along the body axis, tail on
  +x. Velocities, forces and torques are in this frame, about its origin.
* Lab frame: coincides with the swimmer frame at t = 0; the orientation
  quaternion (qw, qx, qy, qz) maps swimmer to lab components.
* Signs: forces and torques are those the fluid exerts; a resistance R gives
  F = -R U.
* Units: any consistent system; presets use SI (m, s, Pa s). Angular
  velocities are rad per time unit; keys ending in ``_hz`` are in Hz.

Configs are dicts with the TOML schema (``preset()`` gives one to start
from); wherever a config is expected a preset name may be given instead.
Bad input raises :class:`ConfigError` (a ``ValueError``) whose message names
the field, exactly as the CLI prints it.
"""

from . import _heliswim
from ._heliswim import (
    ConfigError,
    Model,
    __version__,
    bem,
    calibrate,
    compare,
    dumps,
    hi,
    load,
    loads,
    preset,
    presets,
    resistance,
    rft,
    trajectory,
)


def flow(cfg, points, tail_rotating=True, phase=0.0, frame="lab", mesh=None, free_space=False, solver=None):
    """Fluid velocity around the swimmer at ``points`` (swimmer frame, an
    ``(n, 3)`` array; origin at the body centre), the swimmer at tail phase
    ``phase`` with its force-free velocities from the boundary-integral model.

    Returns the dict of ``heliswim flow --json`` with ``points`` and
    ``velocity`` as ``(n, 3)`` numpy arrays (NaN rows for points inside the
    body or the tail; ``inside`` names the part). ``tail_rotating=False``
    drags the swimmer with its swimming velocities and the tail not spinning
    (the paper's Fig. 5(a)); ``frame="swimmer"`` subtracts the body's
    translation.
    """
    import numpy as np

    d = _heliswim.flow_dict(
        cfg,
        np.ascontiguousarray(points, dtype=float).reshape(-1, 3) if np.ndim(points) == 1 else np.ascontiguousarray(points, dtype=float),
        tail_rotating=tail_rotating,
        phase=phase,
        frame=frame,
        mesh=mesh,
        free_space=free_space,
        solver=solver,
    )
    d["points"] = np.asarray(d["points"], dtype=float).reshape(-1, 3)
    d["velocity"] = np.array([v if v is not None else [np.nan] * 3 for v in d["velocity"]], dtype=float).reshape(-1, 3)
    return d


def _run_case(case, model):
    """One sweep case on a dask worker (the worker imports heliswim; the
    case's config travels as a dict). Returns (True, result) or (False, message)."""
    from . import _heliswim as native

    return native.sweep_case(case, model)


def sweep(cfg, vary, model="rft", client=None):
    """A grid over dotted config keys (last key fastest).

    Returns a dict of 1-D numpy arrays: the varied keys, the results (e.g.
    ``mean_velocity_x``; NaN where a case failed), ``status`` ("ok" or
    "failed") and ``error`` (the message of each failed case).

    ``model``: "rft", "bem" or "hi". Without ``client`` the cases run in
    parallel on this machine. With a ``dask.distributed.Client`` every case is
    a task on the cluster's workers (each with one thread for its dense
    algebra), gathered in grid order, with dask's progress bar; the result is
    the same as the local sweep's, value for value.
    """
    if client is None:
        return _heliswim.sweep(cfg, vary, model)
    from dask.distributed import progress

    cases = _heliswim.sweep_plan(cfg, vary, model)
    futures = client.map(_run_case, cases, model=model, pure=False)
    progress(futures)
    outcomes = client.gather(futures)
    return _heliswim.sweep_assemble(vary, [tuple(o) for o in outcomes])

__all__ = [
    "ConfigError",
    "Model",
    "__version__",
    "bem",
    "calibrate",
    "compare",
    "dumps",
    "flow",
    "hi",
    "load",
    "loads",
    "preset",
    "presets",
    "resistance",
    "rft",
    "sweep",
    "trajectory",
]
