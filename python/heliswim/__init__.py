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
  quaternion (qw, qx, qy, qz) -- scalar first -- maps swimmer to lab
  components. SciPy's order is scalar last:
  ``Rotation.from_quat(np.column_stack([qx, qy, qz, qw]))`` (or
  ``Rotation.from_quat(..., scalar_first=True)`` with SciPy >= 1.14).
* Signs: forces and torques are those the fluid exerts; a resistance R gives
  F = -R U.
* Units: any consistent system; presets use SI (m, s, Pa s). Angular
  velocities are rad per time unit; keys ending in ``_hz`` are in Hz.

Configs are dicts with the TOML schema (``preset()`` gives one to start
from); wherever a config is expected a preset name may be given instead.
Reports are dicts with the keys of the CLI's ``--json``; every vector and
matrix in them is a float64 ``numpy.ndarray``. Keyword arguments default to
the CLI's defaults (``defaults()`` lists them).

Errors derive from :class:`HeliswimError`: bad input raises
:class:`ConfigError` (also a ``ValueError``) whose message names the field,
exactly as the CLI prints it; a problem too large for the memory limit
:class:`ResourceError` (also a ``MemoryError``); a failed computation
:class:`SolverError` (also a ``RuntimeError``); a failed write
:class:`OutputError` (also an ``OSError``).
"""

import functools as _functools
import inspect as _inspect

from ._errors import ConfigError, HeliswimError, OutputError, ResourceError, SolverError
from .types import (
    AverageReport,
    BrownianReport,
    BrownianStatistics,
    CalibrationReport,
    ChannelSpec,
    CompareReport,
    Config,
    ConfigLike,
    Conventions,
    FlowReport,
    HiReport,
    Path,
    SimulatorState,
    FieldCommand,
    MotorCommand,
    SimulatorsState,
    SteppingReport,
    StepOutCurve,
    StepOutReport,
    Vec,
)
from . import _heliswim
from ._heliswim import Model, Simulator, Simulators, __version__, defaults, dumps, load, loads, preset, presets, threads

# Option defaults from the library's request structs (the CLI's too).
_D = _heliswim.defaults()


def _documented(native, command):
    """``native`` with the defaults that its Rust signature takes from the
    request struct of ``command`` shown in its signature (``help()``,
    ``inspect``): the native function computes them from the same structs and
    shows only ``...``."""

    sig = _inspect.signature(native)
    shown = sig.replace(
        parameters=[
            p.replace(default=_D[command][p.name]) if p.default is Ellipsis else p
            for p in sig.parameters.values()
        ]
    )

    @_functools.wraps(native)
    def call(*args, **kwargs):
        return _call_checked(native, shown, args, kwargs)

    call.__signature__ = shown
    return call


def _call_checked(fn, sig, args, kwargs):
    """``fn(*args, **kwargs)`` after checking the arguments against ``sig``
    (:func:`_check_argument`); a TypeError/OverflowError from converting
    them (PyO3's words name the argument) is bad input: a ConfigError."""
    try:
        bound = sig.bind(*args, **kwargs)
    except TypeError as e:
        raise ConfigError(f"{fn.__name__}(): {e}") from None
    for name, value in bound.arguments.items():
        _check_argument(name, value, sig.parameters[name].default)
    try:
        return fn(*args, **kwargs)
    except (TypeError, OverflowError) as e:
        raise ConfigError(f"{fn.__name__}(): {e}") from None


def _checked(fn):
    """A Python-level function with the same argument checks as the wrapped
    native ones: keyword arguments against their defaults' types, and a
    TypeError/OverflowError from converting them a ConfigError."""
    sig = _inspect.signature(fn)

    @_functools.wraps(fn)
    def call(*args, **kwargs):
        return _call_checked(fn, sig, args, kwargs)

    return call


def _check_argument(name, value, default):
    """A keyword argument against the type of its default (the library's
    request field): whole numbers where the default is one (never negative:
    they are counts, periods or seeds), numbers where it is a float, True or
    False where it is a bool. ``None`` is left to the native call."""
    import numbers

    if value is None or default is None or default is _inspect.Parameter.empty:
        return
    what = f"{type(value).__name__} {value!r}"
    if isinstance(default, bool):
        if not isinstance(value, bool) and type(value).__name__ != "bool_":
            raise ConfigError(f"invalid input `{name}`: expected True or False (got {what})")
    elif isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise ConfigError(f"invalid input `{name}`: expected a whole number (got {what})")
        if value < 0:
            raise ConfigError(f"invalid input `{name}`: must be ≥ 0 (got {value})")
    elif isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise ConfigError(f"invalid input `{name}`: expected a number (got {what})")


rft = _documented(_heliswim.rft, "rft")
trajectory = _documented(_heliswim.trajectory, "trajectory")
calibrate = _documented(_heliswim.calibrate, "calibrate")
bem = _documented(_heliswim.bem, "bem")
resistance = _documented(_heliswim.resistance, "resistance")
brownian = _documented(_heliswim.brownian, "brownian")
step_out = _documented(_heliswim.step_out, "step_out")
steer = _documented(_heliswim.steer, "steer")
u_turn = _documented(_heliswim.u_turn, "u_turn")


def brownian_statistics(t, position=None, quaternion=None):
    """MSD, orientation correlation and fitted diffusion coefficients of
    Brownian samples: ``t`` (n_t,) uniform times, ``position`` (N, n_t, 3)
    and ``quaternion`` (N, n_t, 4, scalar first) -- or the dict that
    :func:`brownian` returns as the one argument.

    Returns ``lag``, ``msd``, ``orientation_correlation`` (arrays) and
    ``translational_diffusion`` (long-lag MSD slope / 6),
    ``rotational_diffusion`` (from ln C = a - 2 D_r lag), ``mean_speed``
    (along the swimmer axis), with the fit ranges, as ``heliswim brownian
    --json`` computes them.
    """
    import numpy as np

    if isinstance(t, dict):
        if position is not None or quaternion is not None:
            raise ConfigError("invalid input `position`: give a brownian() result or the three arrays, not both")
        t, position, quaternion = t["t"], t["position"], t["quaternion"]
    for name, value in (("position", position), ("quaternion", quaternion)):
        if value is None:
            raise ConfigError(f"invalid input `{name}`: required with the array `t`")
    return _heliswim.brownian_statistics(
        np.ascontiguousarray(t, dtype=float),
        np.ascontiguousarray(position, dtype=float),
        np.ascontiguousarray(quaternion, dtype=float),
    )
hi = _documented(_heliswim.hi, "hi")
compare = _documented(_heliswim.compare, "compare")
report = _documented(_heliswim.report, "report")


@_checked
def flow(
    cfg,
    points=None,
    plane=None,
    extent=None,
    resolution=_D["flow"]["resolution"],
    offset=_D["flow"]["offset"],
    tail_rotating=_D["flow"]["tail_rotating"],
    phase=_D["flow"]["phase"],
    flow_frame=_D["flow"]["flow_frame"],
    plot=None,
    vtk=None,
    mesh=None,
    free_space=False,
    solver=None,
    channel_diameter=None,
    tol=None,
    estimate_error=False,
):
    """Fluid velocity around the swimmer, the swimmer at tail phase ``phase``
    with its force-free velocities from the boundary-integral model.

    Either ``points`` (an ``(n, 3)`` array, swimmer frame, origin at the body
    centre) or ``plane`` (``"xy"``, ``"xz"`` or ``"yz"`` at the third
    coordinate ``offset``, over ``extent = [a0, a1, b0, b1]`` — default the
    swimmer with half a body length around it — with ``resolution`` points
    along the longer side).

    Returns the dict of ``heliswim flow --json`` with ``points`` and
    ``velocity`` as ``(n, 3)`` numpy arrays (NaN rows for points inside the
    body or the tail; ``inside`` names the part). With a plane also
    ``a``, ``b`` (the grid's coordinates, 1-D) and ``velocity_grid``
    (``(nb, na, 3)``, so ``velocity_grid[j, i]`` is at ``(a[i], b[j])``).
    ``tail_rotating=False`` drags the swimmer with its swimming velocities
    and the tail not spinning (the paper's Fig. 5(a)); ``flow_frame="swimmer"``
    subtracts the body's translation. ``plot`` (.png/.svg, planes only) draws
    speed and streamlines; ``vtk`` (``F.vtu``) writes the field and
    ``F.surface.vtu`` (the solved surfaces) for ParaView.
    ``estimate_error=True`` or ``tol`` add ``error_estimate`` (absolute
    errors, ``velocity`` an ``(n, 3)`` array with NaN rows inside a part)
    and the refinement's keys, as ``--estimate-error`` and ``--tol``
    (without ``plot`` or ``vtk``).
    """
    import numpy as np

    if points is not None:
        points = np.ascontiguousarray(points, dtype=float)
        if points.ndim == 1:
            points = points.reshape(-1, 3)
    d = _heliswim.flow_dict(
        cfg,
        points,
        plane=plane,
        extent=None if extent is None else [float(v) for v in extent],
        resolution=resolution,
        offset=offset,
        tail_rotating=tail_rotating,
        phase=phase,
        flow_frame=flow_frame,
        plot=None if plot is None else str(plot),
        vtk=None if vtk is None else str(vtk),
        mesh=mesh,
        free_space=free_space,
        solver=solver,
        channel_diameter=channel_diameter,
        tol=tol,
        estimate_error=estimate_error,
    )

    def rows(v):
        return np.array([[np.nan] * 3 if x is None else x for x in v], dtype=float).reshape(-1, 3)

    d["points"] = np.asarray(d["points"], dtype=float).reshape(-1, 3)
    d["velocity"] = rows(d["velocity"])
    if "error_estimate" in d:
        d["error_estimate"]["velocity"] = rows(d["error_estimate"]["velocity"])
    g = d.get("grid")
    if g is not None:
        na, nb = g["na"], g["nb"]
        e = g["extent"]
        d["a"] = np.linspace(e[0], e[1], na)
        d["b"] = np.linspace(e[2], e[3], nb)
        d["velocity_grid"] = d["velocity"].reshape(nb, na, 3)
    return d


@_checked
def optimize_body(
    modes=_D["optimize_body"]["modes"],
    nodes=_D["optimize_body"]["nodes"],
    max_iterations=_D["optimize_body"]["max_iterations"],
    plot=None,
    tolerance=_D["optimize_body"]["tolerance"],
):
    """The axisymmetric body of least axial Stokes drag at the volume of a
    unit-diameter sphere (Pironneau 1973), by heliswim's axisymmetric
    boundary-integral solver (``nodes`` Gauss–Legendre nodes per panel) and
    Nelder–Mead over ``modes`` Legendre modes of the meridian's tangent angle.

    Returns the dict of ``heliswim optimize-body --json`` (``drag_ratio``,
    ``tip_angle_deg``, ``mesh_change``, ``best_spheroid_drag_ratio``, ...)
    with ``profile`` as an ``(n, 2)`` array of ``[x, r]``.
    """
    import numpy as np

    d = _heliswim.optimize_body(
        modes=modes,
        nodes=nodes,
        max_iterations=max_iterations,
        plot=None if plot is None else str(plot),
        tolerance=tolerance,
    )
    d["profile"] = np.asarray(d["profile"], dtype=float).reshape(-1, 2)
    return d


_optimize_tail = _documented(_heliswim.optimize_tail, "optimize_tail")


@_functools.wraps(_optimize_tail)
def optimize_tail(*args, **kwargs):
    import numpy as np

    d = _optimize_tail(*args, **kwargs)
    m = d.get("map")
    if m is not None:
        m["x"] = np.asarray(m["x"], dtype=float)
        m["y"] = np.asarray(m["y"], dtype=float)
        m["values"] = np.array([[np.nan if v is None else v for v in row] for row in m["values"]], dtype=float)
    return d


def _run_case(case, model, tol=None, estimate_error=False):
    """One sweep case on a dask worker (the worker imports heliswim; the
    case's config travels as a dict). Returns (True, result) or (False, message)."""
    from . import _heliswim as native

    return native.sweep_case(case, model, tol=tol, estimate_error=estimate_error)


def sweep(cfg, vary, model="rft", client=None, tol=None, estimate_error=False):
    """A grid over dotted config keys (last key fastest).

    Returns a dict of 1-D numpy arrays: the varied keys, the results (e.g.
    ``mean_velocity_x``; NaN where a case failed), ``status`` ("ok" or
    "failed") and ``error`` (the message of each failed case).

    ``model``: "rft", "bem", "hi" or "brownian" (an ensemble per case with the brownian defaults: the config's [thermal] keys can be varied). Without ``client`` the cases run in
    parallel on this machine. With a ``dask.distributed.Client`` every case is
    a task on the cluster's workers (each with one thread for its dense
    algebra), gathered in grid order, with dask's progress bar; the result is
    the same as the local sweep's, value for value.

    ``estimate_error=True`` or ``tol`` (``model`` "bem" or "hi") put error
    bars on every case: ``KEY_error`` columns (absolute), ``relative_error``,
    ``mesh_refine`` (the finest mesh solved), ``solves`` and, with ``tol``,
    ``converged`` (1 or 0), as the CLI's ``--estimate-error`` and ``--tol``.
    """
    if (tol is not None or estimate_error) and model not in ("bem", "hi"):
        field = "tol" if tol is not None else "estimate_error"
        raise ConfigError(f"invalid input `{field}`: error bars need a boundary-integral sweep (model \"bem\" or \"hi\")")
    if client is None:
        return _heliswim.sweep(cfg, vary, model, tol=tol, estimate_error=estimate_error)
    cases = _heliswim.sweep_plan(cfg, vary, model)
    futures = client.map(_run_case, cases, model=model, tol=tol, estimate_error=estimate_error, pure=False)
    _dask_progress(futures)
    outcomes = client.gather(futures)
    return _heliswim.sweep_assemble(vary, [tuple(o) for o in outcomes])


def _dask_progress(futures):
    """dask's progress bar: the notebook widget where ipywidgets is installed,
    the text bar otherwise (a Jupyter kernel without ipywidgets would fail)."""
    from dask.distributed import progress

    try:
        import ipywidgets  # noqa: F401

        notebook = None
    except ImportError:
        notebook = False
    progress(futures, notebook=notebook)

def _table_part(cfg, k, n, settings):
    """One shard of a wall-table build on a dask worker: the part file's text."""
    import os
    import tempfile

    from . import _heliswim as native

    fd, path = tempfile.mkstemp(suffix=".json")
    os.close(fd)
    try:
        native.wall_table(cfg, out=path, shard=f"{k}/{n}", **settings)
        with open(path, encoding="utf-8") as f:
            return f.read()
    finally:
        os.remove(path)


@_checked
def wall_table(
    cfg,
    out=None,
    client=None,
    shards=None,
    heights=_D["wall_table"]["heights"],
    top=_D["wall_table"]["top"],
    pitch_max=_D["wall_table"]["pitch_max"],
    pitches=_D["wall_table"]["pitches"],
    rolls=_D["wall_table"]["rolls"],
    held_out=_D["wall_table"]["held_out"],
    seed=_D["wall_table"]["seed"],
    dry_run=_D["wall_table"]["dry_run"],
):
    settings = dict(
        heights=heights, top=top, pitch_max=pitch_max, pitches=pitches, rolls=rolls, held_out=held_out, seed=seed
    )
    if client is None or dry_run:
        return _heliswim.wall_table(cfg, out=out, dry_run=dry_run, **settings)
    if out is None:
        raise ConfigError("invalid input `out`: give the table file to write (e.g. out='T.npz')")
    import os
    import tempfile

    if isinstance(cfg, str):
        cfg = preset(cfg)
    n = shards or max(1, len(client.scheduler_info().get("workers", {})))
    futures = [client.submit(_table_part, cfg, k, n, settings, pure=False) for k in range(n)]
    _dask_progress(futures)
    texts = client.gather(futures)
    with tempfile.TemporaryDirectory() as d:
        paths = []
        for k, text in enumerate(texts):
            path = os.path.join(d, f"part-{k}.json")
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
            paths.append(path)
        return _heliswim.wall_table_merge(paths, out)


wall_table_validate = _documented(_heliswim.wall_table_validate, "wall_table_validate")
wall_orbit = _documented(_heliswim.wall_orbit, "wall_orbit")


def _stub_docs():
    """The docstrings of the type stubs (``__init__.pyi``, installed with the
    package), by function name: the one text that ``help()``, IDEs and the
    stubs show."""
    import ast
    import pathlib

    tree = ast.parse(pathlib.Path(__file__).with_name("__init__.pyi").read_text(encoding="utf-8"))
    docs = {}
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            doc = ast.get_docstring(node)
            if doc:
                docs.setdefault(node.name, doc)
    return docs


# help(hs.rft) shows the stub's text (the native functions carry one line).
for _name, _doc in _stub_docs().items():
    _f = globals().get(_name)
    if callable(_f) and hasattr(_f, "__code__"):
        _f.__doc__ = _doc
del _name, _doc, _f

__all__ = [
    "ConfigError",
    "HeliswimError",
    "Model",
    "Simulator",
    "Simulators",
    "OutputError",
    "ResourceError",
    "SolverError",
    "__version__",
    "bem",
    "brownian",
    "brownian_statistics",
    "calibrate",
    "compare",
    "defaults",
    "dumps",
    "flow",
    "hi",
    "load",
    "loads",
    "optimize_body",
    "optimize_tail",
    "preset",
    "presets",
    "report",
    "resistance",
    "rft",
    "steer",
    "step_out",
    "sweep",
    "threads",
    "trajectory",
    "u_turn",
    "wall_orbit",
    "wall_table",
    "wall_table_validate",
]
