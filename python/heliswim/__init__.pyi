"""Type stubs of heliswim (see the module docstring for frames, signs and units).

Reports are dicts with the keys of the CLI's ``--json``; every vector and
matrix in them is a float64 ``numpy.ndarray`` (``Vec``), scalars are Python
floats and ints. Keyword defaults are the CLI's (``defaults()``); a test
checks these stubs against them.
"""

from os import PathLike
from typing import Any, Dict, List, Literal, Mapping, Optional, Sequence, overload

import numpy as np
import numpy.typing as npt

from ._errors import ConfigError as ConfigError
from ._errors import HeliswimError as HeliswimError
from ._errors import OutputError as OutputError
from ._errors import ResourceError as ResourceError
from ._errors import SolverError as SolverError

from typing import final

__version__: str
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

from .types import (
    Vec as Vec,
    Config as Config,
    ConfigLike as ConfigLike,
    Path as Path,
    Conventions as Conventions,
    ChannelSpec as ChannelSpec,
    AverageReport as AverageReport,
    BrownianReport as BrownianReport,
    BrownianStatistics as BrownianStatistics,
    SteppingReport as SteppingReport,
    SimulatorState as SimulatorState,
    FieldCommand as FieldCommand,
    MotorCommand as MotorCommand,
    SimulatorsState as SimulatorsState,
    CalibrationReport as CalibrationReport,
    HiReport as HiReport,
    FlowReport as FlowReport,
    CompareReport as CompareReport,
    StepOutCurve as StepOutCurve,
    StepOutReport as StepOutReport,
)

def presets() -> List[str]:
    """Names of the built-in presets (every case of the paper), as `heliswim presets list`."""

def threads() -> int:
    """Threads heliswim's parallel work uses when called from this thread (its pool's width; dense algebra follows it, and concurrent calls do not change it)."""

def preset(name: str) -> Config:
    """A preset as a config dict (SI units)."""

def load(path: Path) -> Config:
    """Read a TOML config file into a dict (checked against the schema)."""

def loads(text: str) -> Config:
    """Parse TOML text into a config dict."""

def dumps(cfg: Mapping[str, Any]) -> str:
    """A config dict as TOML text."""

def defaults() -> Dict[str, Dict[str, Any]]:
    """Every command's option defaults ``{command: {option: value}}``, from
    the library's request structs (the CLI's ``--help`` shows the same)."""

def rft(
    cfg: ConfigLike,
    phases: int = 64,
    frame: Optional[Literal["lab", "body"]] = None,
    dofs: Optional[str] = None,
    coefficients: Optional[Literal["lighthill", "gray-hancock"]] = None,
) -> AverageReport:
    """Period-averaged RFT swimming: the dict of `heliswim rft --json`.
    ``frame`` (the actuation frame), ``dofs`` and ``coefficients`` override
    the config's, as the CLI's ``--frame``, ``--dofs``, ``--coefficients``."""

def flow(
    cfg: ConfigLike,
    points: Optional[npt.ArrayLike] = None,
    plane: Optional[Literal["xy", "xz", "yz"]] = None,
    extent: Optional[Sequence[float]] = None,
    resolution: int = 120,
    offset: float = 0.0,
    tail_rotating: bool = True,
    phase: float = 0.0,
    flow_frame: Literal["lab", "swimmer"] = "lab",
    plot: Optional[Path] = None,
    vtk: Optional[Path] = None,
    mesh: Optional[float] = None,
    free_space: bool = False,
    solver: Optional[str] = None,
    channel_diameter: Optional[float] = None,
    tol: Optional[float] = None,
    estimate_error: bool = False,
) -> FlowReport:
    """Fluid velocity at ``points`` ((n, 3), swimmer frame) or on a ``plane``
    around the swimmer at tail phase ``phase``: the dict of `heliswim flow --json`
    (with ``estimate_error``/``tol``, its error bars)."""

def optimize_tail(
    cfg: ConfigLike,
    objective: Literal["speed", "efficiency"] = "speed",
    model: str = "rft",
    vary: List[str] = ["amplitude", "wavelength"],
    fix: Literal["tail-length", "arc-length"] = "tail-length",
    start: Optional[List[float]] = None,
    max_evaluations: int = 400,
    tolerance: float = 1e-09,
    map_points: int = 21,
    plot: Optional[Path] = None,
) -> Dict[str, Any]:
    """The helical tail that swims farthest per motor turn (``objective =
    "speed"``: ``U/f_m``) or most efficiently (``"efficiency"``: Purcell's
    ``D_x U²/P``) for the config's body, varying ``vary`` (``amplitude``,
    ``wavelength``, ``length``) by Nelder–Mead with ``model`` ``"rft"`` or
    ``"bem"``: the dict of `heliswim optimize-tail --json` (``optimum`` by
    parameter name, ``objective``, ``pitch_angle_deg``, ``evaluations``,
    ``map`` with ``plot``)."""

def optimize_body(
    modes: int = 3,
    nodes: int = 8,
    max_iterations: int = 120,
    plot: Optional[Path] = None,
    tolerance: float = 2e-06,
) -> Dict[str, Any]:
    """The least-drag axisymmetric body at the volume of a unit-diameter
    sphere: the dict of `heliswim optimize-body --json` with ``profile`` an
    (n, 2) array of ``[x, r]``."""

def report(out_dir: Path = "heliswim-report", quick: bool = False) -> Dict[str, Any]:
    """Reproduce the paper's covered tables and figures into ``out_dir``
    (``index.html``, PNG figures, ``report.json``): the dict of
    `heliswim report --json`."""

@overload
def bem(
    cfg: ConfigLike,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    time_stepping: Literal[False] = False,
    periods: int = 1,
    compare_free_space: bool = False,
    solver: Optional[str] = None,
    phases: int = 64,
    rtol: float = 1e-05,
    frame: Optional[Literal["lab", "body"]] = None,
    dofs: Optional[str] = None,
    tol: Optional[float] = None,
    estimate_error: bool = False,
) -> AverageReport:
    """Boundary-integral period averages (the dict of `heliswim bem --json`),
    or with ``time_stepping=True`` the swimmer moved in time relative to free
    space, its channel or a plane wall. ``mesh`` scales the panel density,
    ``solver`` chooses the linear solver ("auto", "dense", "mixed",
    "hmatrix"); ``frame`` (the actuation frame) and ``dofs`` override the
    config's, as the CLI's ``--frame`` and ``--dofs``. ``estimate_error``
    adds each average's error estimate (``error_estimate``, absolute, the
    same keys and shapes; two coarser solves); ``tol`` refines the mesh
    (×1.25 a step) until every estimated relative error is at most ``tol``
    (``converged``, ``mesh_refine``, ``solves``), as ``--tol``."""
@overload
def bem(
    cfg: ConfigLike,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    *,
    time_stepping: Literal[True],
    periods: int = 1,
    compare_free_space: bool = False,
    solver: Optional[str] = None,
    phases: int = 64,
    rtol: float = 1e-05,
    frame: Optional[Literal["lab", "body"]] = None,
    dofs: Optional[str] = None,
    tol: Optional[float] = None,
    estimate_error: bool = False,
) -> SteppingReport: ...
def hi(
    cfg: ConfigLike,
    quick: bool = False,
    samples: int = 64,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    solver: Optional[str] = None,
    tol: Optional[float] = None,
    estimate_error: bool = False,
) -> HiReport:
    """HI coefficients of eqs. (15)-(19): the dict of `heliswim hi --json`;
    with ``estimate_error`` or ``tol`` the quick run's coefficients with
    their error estimate, as ``--estimate-error`` and ``--tol``."""

def calibrate(
    cfg: ConfigLike,
    observed_speed: Optional[float] = None,
    observed_rotation_hz: Optional[float] = None,
    tol: float = 1e-10,
) -> CalibrationReport:
    """Υ_T,x and Υ_R,x that make RFT reproduce an observed speed (length/time)
    and body rotation (Hz): the dict of `heliswim calibrate --json`."""

@overload
def resistance(
    cfg: ConfigLike,
    part: Literal["swimmer", "body", "tail"] = "swimmer",
    model: Literal["rft", "improved-rft", "bem"] = "bem",
    phase: float = 0.0,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    solver: Optional[str] = None,
    tol: None = None,
    estimate_error: Literal[False] = False,
) -> Vec:
    """Resistance at tail phase ``phase`` (rad), about the body centre, fluid
    wrench = -R·motion: (12, 12) ordered [body U, body Ω, tail U, tail Ω]
    for "swimmer", (6, 6) ordered [U, Ω] for "body" or "tail". With
    ``estimate_error=True`` or ``tol``, the dict of `heliswim resistance
    --json --estimate-error` instead: ``matrix`` and
    ``error_estimate["matrix"]`` arrays, ``converged``, ``solves``."""
@overload
def resistance(
    cfg: ConfigLike,
    part: Literal["swimmer", "body", "tail"] = "swimmer",
    model: Literal["rft", "improved-rft", "bem"] = "bem",
    phase: float = 0.0,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    solver: Optional[str] = None,
    *,
    tol: Optional[float] = None,
    estimate_error: Literal[True],
) -> Dict[str, Any]: ...
@overload
def resistance(
    cfg: ConfigLike,
    part: Literal["swimmer", "body", "tail"] = "swimmer",
    model: Literal["rft", "improved-rft", "bem"] = "bem",
    phase: float = 0.0,
    mesh: Optional[float] = None,
    free_space: bool = False,
    channel_diameter: Optional[float] = None,
    solver: Optional[str] = None,
    *,
    tol: float,
    estimate_error: bool = False,
) -> Dict[str, Any]: ...

def brownian(
    cfg: ConfigLike,
    part: Literal["swimmer", "locked", "body", "tail"] = "swimmer",
    model: Literal["rft", "improved-rft", "bem", "wall-table"] = "rft",
    trajectories: int = 1000,
    duration: Optional[float] = None,
    dt: Optional[float] = None,
    samples: int = 200,
    seed: Optional[int] = None,
    mesh: Optional[float] = None,
    out: Optional[Path] = None,
    plot: Optional[Path] = None,
) -> BrownianReport:
    """Brownian ensemble of ``trajectories`` trajectories from the lab
    origin (the config's ``[thermal]``: ``temperature`` or ``kT``, ``seed``,
    ``tumble_rate``): overdamped Langevin dynamics with the rigid mobility of
    ``model``, the motor running (``part="swimmer"``), stopped
    (``"locked"``), or the body or tail alone. ``duration`` defaults to 20
    decorrelation times of the axis, ``dt`` to the smallest of 1/16 of the
    tail's relative period, 0.01/(kT tr M_ΩΩ), 0.01/tumble rate and the
    sample interval. Returns the statistics (``lag``, ``msd``,
    ``orientation_correlation``, fitted ``translational_diffusion``,
    ``rotational_diffusion``, ``mean_speed``), the model's ``prediction``,
    and the samples ``t`` (n_t,), ``position`` (N, n_t, 3), ``quaternion``
    (N, n_t, 4). The same seed gives the same ensemble on any number of
    threads.

    With the config's ``[wall]`` and ``model="wall-table"`` (its ``[model]
    table``) the walkers move next to the wall with the table's mobility and
    the drift kT ∇·M; a walker that leaves the table stops (NaN samples
    after), and ``near_wall`` gives the fates, escape probability, time in
    the table, height and pitch histograms and circle radii; the MSD
    statistics are present only when every walker stayed to the end."""

def brownian_statistics(
    t: Any,
    position: Optional[npt.ArrayLike] = None,
    quaternion: Optional[npt.ArrayLike] = None,
) -> BrownianStatistics:
    """Statistics of samples ``t`` (n_t,), ``position`` (N, n_t, 3),
    ``quaternion`` (N, n_t, 4), or of the dict :func:`brownian` returns."""

def trajectory(
    cfg: ConfigLike,
    periods: int = 3,
    samples_per_period: int = 64,
    rtol: float = 1e-09,
    atol: float = 1e-12,
    duration: Optional[float] = None,
    samples: Optional[int] = None,
) -> Dict[str, Vec]:
    """Trajectory over whole periods (or ``duration``, in the config's time
    unit, with ``samples`` output intervals) of the config's model (RFT, or with
    ``[model] kind = "wall-table"`` the wall table above its ``[wall]``):
    1-D arrays named like the CSV columns (t, x, y, z, qw, qx, qy, qz,
    tail_phase, u_x, ..., motor_power). The quaternion is scalar first;
    SciPy's ``Rotation.from_quat`` wants ``np.column_stack([qx, qy, qz,
    qw])``. With the wall table also ``wall`` (the dict of the JSON's wall
    block: distances, ``drift_velocity``, ``turning_rate``, ``circling``,
    ``speed_along_wall``, ``radius_of_curvature``, ``heading_per_period``)
    and, if the swimmer left the table's range, ``stopped`` (the message;
    the arrays hold the samples up to there). External loads (``[magnet]``
    with ``[field]``, ``[gravity]``) enter the balance; a passive body or a
    static field has no period and needs ``duration``."""

def wall_table(
    cfg: ConfigLike,
    out: Optional[Path] = None,
    client: Optional[Any] = None,
    shards: Optional[int] = None,
    heights: int = 16,
    top: Optional[float] = None,
    pitch_max: float = 0.35,
    pitches: int = 9,
    rolls: int = 16,
    held_out: int = 24,
    seed: int = 2026,
    dry_run: bool = False,
) -> Dict[str, Any]:
    """Build the swimmer's wall table (``out``, an ``.npz`` that
    ``np.load`` opens): the boundary-integral grand resistance above a
    plane wall over ``heights`` × ``pitches`` (within ±``pitch_max`` rad) ×
    ``rolls``, with the error estimate from ``held_out`` points. The dict
    of `heliswim wall-table build --json`. With a ``dask.distributed``
    ``client`` the solves run as ``shards`` tasks (default: one per worker)
    and are merged here, byte-identical to a one-machine build;
    ``dry_run`` plans (solves, memory, time from one timed solve)."""

def wall_orbit(
    cfg: ConfigLike,
    table: Optional[Path] = None,
    max_periods: int = 5000,
    samples_per_period: int = 16,
    rtol: float = 1e-07,
    settle: float = 1e-06,
    plot: Optional[Path] = None,
    out: Optional[Path] = None,
) -> Dict[str, Any]:
    """The swimmer's long-time fate above a plane wall with the wall table
    (``table``, or the config's ``[model] table``): the dict of `heliswim
    wall-orbit --json` — ``fate`` (``settles``, ``reaches-wall``,
    ``escapes``, ``pitch-out-of-range``, ``undecided``), the section points
    (``section_time``, ``section_height``, ``section_pitch``: arrays, once
    per tail turn), ``fixed_point`` (height, pitch, ``eigenvalues`` of the
    section map, ``stable``), ``settled`` (``radius_of_curvature``,
    ``speed_along_wall``, ``turning_rate``, ``circling``) and ``wall``."""

def wall_table_validate(
    cfg: ConfigLike,
    table: Path,
    periods: int = 2,
    rtol: float = 1e-05,
) -> Dict[str, Any]:
    """The wall table model against direct boundary-integral time stepping
    from four starts, and its free-space limit at the table's top height:
    the dict of `heliswim wall-table validate --json`."""

def compare(cfg: ConfigLike, periods: int = 10) -> CompareReport:
    """Classic RFT, improved RFT (BEM-extracted HI) and boundary integral in
    6 DOF, free space: the dict of `heliswim compare --json`."""

def sweep(
    cfg: ConfigLike,
    vary: Mapping[str, Sequence[float]],
    model: Literal["rft", "bem", "hi", "brownian"] = "rft",
    client: Optional[Any] = None,
    tol: Optional[float] = None,
    estimate_error: bool = False,
) -> Dict[str, npt.NDArray[Any]]:
    """Grid over dotted config keys (last key fastest): float columns of the
    varied keys then the results (NaN where a case failed), and text columns
    ``status`` ("ok"/"failed") and ``error``; with ``estimate_error`` or
    ``tol`` (models "bem", "hi") also each result's ``KEY_error`` columns."""

@final
class Model:
    """A validated swimmer and its hydrodynamic model, built once.

    ``kind``: None (the config's model.kind: RFT, classic or improved),
    "rft", "improved-rft" or "bem" (assembles and solves once).
    """

    def __new__(cls, cfg: ConfigLike, kind: Optional[str] = None) -> "Model": ...
    @property
    def kind(self) -> str: ...
    @overload
    def velocity(self, phase: float) -> Vec: ...
    @overload
    def velocity(self, phase: npt.ArrayLike) -> Vec:
        """[U_x, U_y, U_z, Ω_x, Ω_y, Ω_z] of the body at tail phase ``phase``
        (rad): (6,) for a float, (n, 6) for an array of n phases; swimmer
        frame, about the body centre."""
    @overload
    def resistance(self, phase: float) -> Vec: ...
    @overload
    def resistance(self, phase: npt.ArrayLike) -> Vec:
        """The 12×12 grand resistance at tail phase ``phase`` (rad): (12, 12)
        for a float, (n, 12, 12) for an array of n phases."""

@final
class Simulator:
    """A swimmer stepped under commands chosen from its state: closed-loop
    control (see the guide's control page).

    ``rtol``, ``atol``: None for the trajectory's (1e-9, 1e-12).
    ``model``: None (the config's model.kind: RFT, classic or improved, or
    the wall table), "rft", "improved-rft", "wall-table" or "bem" (a
    boundary-integral solve per evaluation: slow). ``seed``: the noise's
    seed (None: the config's thermal.seed). Steps are integrated to
    ``rtol``/``atol`` (the trajectory's: a run of steps under the config's
    own command is ``trajectory(cfg)``); with a ``[thermal]`` table and
    ``noise`` the steps carry its thermal noise (in free space, or above a plane wall with ``model="wall-table"``), in
    sub-steps of at most ``noise_substep`` (None: the rule of the guide).

    A command part left None is the config's own for that step. A contact
    (a wall, a wall table's range left) ends the episode: the state's
    ``ended`` says why, and ``step`` is refused until ``reset``. Bad input
    raises :class:`ConfigError` naming the argument.
    """

    def __new__(
        cls,
        cfg: ConfigLike,
        model: Optional[str] = None,
        seed: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        noise: bool = True,
        noise_substep: Optional[float] = None,
    ) -> "Simulator": ...
    def reset(
        self, seed: Optional[int] = None, state: Optional[Mapping[str, Any]] = None
    ) -> SimulatorState:
        """Start a new episode at ``state`` (keys ``position``, ``quaternion``
        (w, x, y, z), ``phase``, ``t``; missing ones at
        the lab origin, aligned, 0), re-seeding the noise with ``seed``
        (None: keep drawing from the current stream)."""
    def step(
        self,
        dt: float,
        field: Optional[FieldCommand] = None,
        motor: Optional[MotorCommand] = None,
        force: Optional[npt.ArrayLike] = None,
        torque: Optional[npt.ArrayLike] = None,
    ) -> SimulatorState:
        """Advance by exactly ``dt`` under the command: ``field`` (needs a
        [magnet]), ``motor`` (a motor-driven swimmer), ``force`` and
        ``torque`` on the body (lab frame, (3,), about the body centre);
        returns the new state."""
    @property
    def state(self) -> SimulatorState: ...
    @property
    def ended(self) -> Optional[str]: ...
    @property
    def noisy(self) -> bool: ...
    @property
    def model(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def conventions(self) -> Conventions:
        """The reports' conventions block: frames, units, the fluid domain
        the model sees (RFT leaves a config's [channel] out and says so),
        the config's sections the simulator does not use."""

@final
class Simulators:
    """``n`` independent swimmers of one config stepped in parallel (the
    GIL released): reinforcement learning and Monte-Carlo control. Swimmer
    i draws its noise from stream i of ``seed``. Commands and states as
    :class:`Simulator`'s, every entry either one value for all or one row
    per swimmer; a swimmer whose episode ended stays where it stopped
    (``done``)."""

    def __new__(
        cls,
        cfg: ConfigLike,
        n: int,
        model: Optional[str] = None,
        seed: Optional[int] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        noise: bool = True,
        noise_substep: Optional[float] = None,
    ) -> "Simulators": ...
    def reset(
        self, seed: Optional[int] = None, state: Optional[Mapping[str, Any]] = None
    ) -> SimulatorsState:
        """Start new episodes (``state`` rows per swimmer or one for all)."""
    def step(
        self,
        dt: float,
        field: Optional[FieldCommand] = None,
        motor: Optional[MotorCommand] = None,
        force: Optional[npt.ArrayLike] = None,
        torque: Optional[npt.ArrayLike] = None,
    ) -> SimulatorsState:
        """Advance every swimmer still in its episode by ``dt``."""
    @property
    def state(self) -> SimulatorsState: ...
    @property
    def conventions(self) -> Conventions: ...
    def __len__(self) -> int: ...

def step_out(
    cfg: ConfigLike,
    model: Literal["rft", "improved-rft", "bem"] = "rft",
    points: int = 20,
    rtol: float = 1e-06,
    periods: int = 60,
    plot: Optional[Path] = None,
) -> StepOutReport:
    """Step-out of a magnetically turned swimmer in its rotating ``[field]``
    (`heliswim step-out --json`): ``step_out_frequency`` (Hz; bisection to
    ``rtol``), ``estimate`` (m⊥B/(2πζ) at the start) and ``curve`` (arrays
    from 0.1 to 2 × the step-out frequency: ``frequency``, ``speed`` along
    the field's axis, ``rotation_hz``, ``synchronous``, ``wobble_angle`` in
    degrees)."""

def steer(
    cfg: ConfigLike,
    target: Optional[Sequence[float]] = None,
    model: Literal["rft", "improved-rft", "bem"] = "rft",
    tol: float = 0.001,
    periods: int = 10,
    path: Optional[Path] = None,
    table_out: Optional[Path] = None,
) -> Dict[str, Any]:
    """The rotating field that moves a magnetically turned swimmer at the
    lab velocity ``target`` (`heliswim steer --json`), gravity compensated:
    ``axis`` (lab unit vector), ``frequency``, ``strength``,
    ``minimum_strength``, ``step_out_frequency``, ``achieved_velocity``,
    ``relative_error``. A target beyond step-out raises ConfigError. With
    ``path`` (a CSV t,x,y,z of waypoints) instead: ``legs`` (each with its
    field), ``arrived`` and ``errors`` at the waypoints of the simulated
    path, the field table written to ``table_out``."""

def u_turn(
    cfg: ConfigLike,
    model: Literal["rft", "improved-rft", "bem"] = "rft",
    initial_angle: float = 5.0,
    samples: int = 3000,
    plot: Optional[Path] = None,
) -> Dict[str, Any]:
    """A magnetotactic swimmer's U-turn when its static field reverses
    (`heliswim u-turn --json`): ``time`` and ``diameter`` beside the
    alignment law's ``predicted_time`` (2τ ln cot(δ/2)) and
    ``predicted_diameter`` (v τ (π − 2δ)), ``alignment_time`` τ = ζ_r/(mB),
    ``wobble``, the ``path`` ((n, 3) array, lab) and ``times``."""
