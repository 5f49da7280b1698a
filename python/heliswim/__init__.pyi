"""Type stubs of heliswim (see the module docstring for frames, signs and units)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Config = Dict[str, Any]
"""A config dict with the TOML schema: cfg["tail"]["amplitude"], ..."""

ConfigLike = Union[str, Mapping[str, Any]]
"""A config dict, or the name of a preset."""

class ConfigError(ValueError):
    """Invalid input; the message names the field (e.g. `tail.radius`)."""

def presets() -> List[str]:
    """Names of the built-in presets (every case of the paper), as `heliswim presets list`."""

def preset(name: str) -> Config:
    """A preset as a config dict (SI units)."""

def load(path: Union[str, "PathLike[str]"]) -> Config:
    """Read a TOML config file into a dict (checked against the schema)."""

def loads(text: str) -> Config:
    """Parse TOML text into a config dict."""

def dumps(cfg: Mapping[str, Any]) -> str:
    """A config dict as TOML text."""

def rft(cfg: ConfigLike, phases: int = 64) -> Dict[str, Any]:
    """Period-averaged RFT swimming: the dict of `heliswim rft --json`.

    Keys include ``mean_velocity`` [U_x, U_y, U_z] (swimmer frame, length/time),
    ``mean_angular_velocity`` (rad/time), ``mean_body_rotation_hz``, ``period``,
    ``motor_power_mean`` and ``net_velocity_lab`` (lab frame, screw axis).
    """

def flow(
    cfg: ConfigLike,
    points: Optional[Any] = None,
    plane: Optional[str] = None,
    extent: Optional[Sequence[float]] = None,
    resolution: int = 120,
    offset: float = 0.0,
    tail_rotating: bool = True,
    phase: float = 0.0,
    frame: str = "lab",
    plot: Optional[Union[str, "PathLike[str]"]] = None,
    vtk: Optional[Union[str, "PathLike[str]"]] = None,
    mesh: Optional[float] = None,
    free_space: bool = False,
    solver: Optional[str] = None,
) -> Dict[str, Any]:
    """Fluid velocity at ``points`` ((n, 3), swimmer frame) or on a ``plane``
    ("xy", "xz", "yz" at ``offset``, over ``extent``, ``resolution`` points
    along the longer side) around the swimmer at tail phase ``phase``: the
    dict of `heliswim flow --json` with ``points`` and ``velocity`` as (n, 3)
    arrays (NaN rows inside a part; ``inside`` names it), and for a plane
    ``a``, ``b`` and ``velocity_grid`` (nb, na, 3). ``tail_rotating=False``
    drags the swimmer (Fig. 5(a)); ``frame="swimmer"`` subtracts the body's
    translation; ``plot`` draws speed and streamlines; ``vtk`` writes
    ``F.vtu`` and ``F.surface.vtu``."""
    ...

def optimize_body(
    modes: int = 3,
    spacing: float = 0.06,
    max_iterations: int = 120,
    plot: Optional[Union[str, "PathLike[str]"]] = None,
) -> Dict[str, Any]:
    """The least-drag axisymmetric body at the volume of a unit-diameter
    sphere: the dict of `heliswim optimize-body --json` with ``profile`` an
    (n, 2) array of ``[x, r]``."""
    ...

def report(out_dir: Union[str, "PathLike[str]"], quick: bool = False) -> Dict[str, Any]:
    """Reproduce the paper's covered tables and figures into ``out_dir``
    (``index.html``, PNG figures, ``report.json``): the dict of
    `heliswim report --json`. ``quick`` drops refinements, the joint table
    and the robots' channel (about 30 s instead of a few minutes)."""
    ...

def bem(
    cfg: ConfigLike,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    time_stepping: bool = False,
    periods: int = 1,
    compare_free_space: bool = False,
    solver: Optional[str] = None,
) -> Dict[str, Any]:
    """Boundary-integral swimming: the dict of `heliswim bem --json`.

    ``solver`` overrides ``mesh.solver``: ``"auto"`` (mixed-precision dense
    solve up to 6,000 unknowns, H-matrix + GMRES above), ``"dense"`` (the
    double-precision LU, the reference), ``"mixed"`` or ``"hmatrix"``.

    ``mesh`` refines the panels (2 = half as large); ``time_stepping`` moves the
    swimmer over ``periods`` relative to free space, its channel or a plane
    ``[wall]`` (the trajectory summary; with a wall also ``wall``: distance,
    ``turning_rate``, ``circling``, ``radius_of_curvature``, drift). A config
    with a wall needs ``time_stepping=True``; ``compare_free_space`` also runs
    the same swimmer without the wall (key ``wall_free_space``). Time
    stepping also reports ``linear_solves``: ``method`` (``"mixed"``),
    ``solves``, ``preconditioners_built``, ``gmres_steps``, ``fallbacks``
    and the seconds spent in ``assembly_seconds``,
    ``factorisation_seconds`` and ``gmres_seconds``. Its integrator lands on
    every second sample; the sample between is interpolated (fourth order)
    and solved.
    Assembly and dense LU take seconds to a minute; the GIL is released.
    """

def hi(cfg: ConfigLike, quick: bool = False, samples: int = 64) -> Dict[str, Any]:
    """HI coefficients of eqs. (15)-(19): the dict of `heliswim hi --json`
    (``upsilon_t_x``, ``upsilon_t_lateral``, ``upsilon_r_x``, ``phase_angle`` in rad).
    Without ``quick`` also the mesh-refined, free-space and ramp checks."""

def calibrate(
    cfg: ConfigLike,
    observed_speed: Optional[float] = None,
    observed_rotation_hz: Optional[float] = None,
    tol: float = 1e-10,
) -> Dict[str, Any]:
    """Υ_T,x and Υ_R,x that make RFT reproduce an observed speed (length/time)
    and body rotation (Hz): the dict of `heliswim calibrate --json`. A species
    preset supplies its Table III observation."""

def resistance(
    cfg: ConfigLike, part: str = "swimmer", model: str = "rft"
) -> npt.NDArray[np.float64]:
    """Resistance at tail phase 0, about the body centre, fluid wrench = -R·motion.

    ``part``: "swimmer" → (12, 12) ordered [body U, body Ω, tail U, tail Ω];
    "body" or "tail" → (6, 6) ordered [U, Ω]. ``model``: "rft", "improved-rft" or "bem".
    """

def trajectory(
    cfg: ConfigLike,
    periods: int = 5,
    samples_per_period: int = 64,
    rtol: float = 1e-9,
    atol: float = 1e-12,
) -> Dict[str, npt.NDArray[np.float64]]:
    """RFT trajectory over whole periods: 1-D arrays named like the CSV columns
    (t, x, y, z, qw, qx, qy, qz, tail_phase, u_x, ..., motor_power)."""

def compare(cfg: ConfigLike, periods: int = 10) -> Dict[str, Any]:
    """Classic RFT, improved RFT (BEM-extracted HI) and boundary integral in
    6 DOF, free space: the dict of `heliswim compare --json`."""

def sweep(
    cfg: ConfigLike,
    vary: Mapping[str, Sequence[float]],
    model: str = "rft",
    client: Optional[Any] = None,
) -> Dict[str, npt.NDArray[Any]]:
    """Grid over dotted config keys (last key fastest): float columns of the
    varied keys then the results (e.g. ``mean_velocity_x``; NaN where a case
    failed), and text columns ``status`` ("ok"/"failed") and ``error``.
    ``model``: "rft", "bem" or "hi". With a ``dask.distributed.Client`` each
    case is a task on the cluster; the result equals the local sweep's."""

class Model:
    """A validated swimmer and its hydrodynamic model, built once.

    ``kind``: None (the config's model.kind: RFT, classic or improved),
    "rft", "improved-rft" or "bem" (assembles and solves once).
    """

    def __init__(self, cfg: ConfigLike, kind: Optional[str] = None) -> None: ...
    @property
    def kind(self) -> str: ...
    def velocity(self, phase: float) -> npt.NDArray[np.float64]:
        """(6,) [U_x, U_y, U_z, Ω_x, Ω_y, Ω_z] of the body at tail phase ``phase``
        (rad): swimmer frame, about the body centre."""
    def resistance(self, phase: float) -> npt.NDArray[np.float64]:
        """(12, 12) grand resistance at tail phase ``phase`` (rad)."""
