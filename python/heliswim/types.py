"""The types of heliswim's reports (TypedDicts) and inputs, for type checkers
and readers: every vector and matrix in a report is a float64 ``numpy.ndarray``
(``Vec``); scalars are Python floats and ints; the keys are those of the
CLI's ``--json``."""

from os import PathLike
from typing import Any, Dict, List, Mapping, NotRequired, Optional, TypedDict, Union

import numpy as np
import numpy.typing as npt

Vec = npt.NDArray[np.float64]
"""A float64 array: (3,) vectors (swimmer frame unless the key says lab), (n, 3), (6, 6), ..."""

Config = Dict[str, Any]
"""A config dict with the TOML schema: cfg["tail"]["amplitude"], ..."""

ConfigLike = Union[str, Mapping[str, Any]]
"""A config dict, or the name of a preset."""

Path = Union[str, "PathLike[str]"]
"""A file or folder path."""

class Conventions(TypedDict):
    """How to read a report's numbers."""

    model: str
    actuation_frame: str
    dofs: str
    coefficients: str
    handedness: str
    frames: str
    units: str

class ChannelSpec(TypedDict):
    diameter: float
    length: float
    offset: Vec
    capped: bool

class _AverageRequired(TypedDict):
    source: str
    conventions: Conventions
    mean_velocity: Vec
    """(3,) period-averaged [U_x, U_y, U_z] of the body (swimmer frame, length/time)."""
    mean_angular_velocity: Vec
    """(3,) period-averaged [Ω_x, Ω_y, Ω_z] (rad/time)."""
    mean_body_rotation_hz: float
    period: float
    motor_rate: float
    motor_rate_hz: float
    body_force_mean: Vec
    tail_force_mean: Vec
    body_torque_mean: Vec
    tail_torque_mean: Vec
    constraint_force_mean: Vec
    constraint_torque_mean: Vec
    motor_torque_mean: float
    motor_power_mean: float
    max_lateral_speed: float
    net_velocity_lab: Vec
    """(3,) long-time lab-frame velocity along the screw axis."""
    net_speed: float
    tail: Dict[str, float]

class AverageReport(_AverageRequired, total=False):
    """`heliswim rft --json` and `heliswim bem --json`."""

    reference: Dict[str, Any]
    other_frame: Dict[str, Any]
    reynolds_number: Optional[float]
    unknowns: int
    seconds: float
    panels: Vec
    channel: Optional[ChannelSpec]
    memory_bytes: int
    solver: str
    fast_solve: Dict[str, Any]

class _SteppingRequired(TypedDict):
    source: str
    conventions: Conventions
    duration: float
    periods: int
    samples: int
    mean_velocity: Vec
    mean_angular_velocity: Vec
    mean_lab_velocity: Vec
    final_position: Vec
    motor_power_mean: float
    steps: int
    rejected_steps: int
    evaluations: int

class SteppingReport(_SteppingRequired, total=False):
    """`heliswim bem --time-stepping --json`."""

    body_force_mean: Vec
    tail_force_mean: Vec
    unknowns: int
    seconds: float
    linear_solves: Dict[str, Any]
    wall: Dict[str, Any]
    wall_free_space: Dict[str, Any]

class _CalibrationRequired(TypedDict):
    source: str
    conventions: Conventions
    observed_speed: float
    observed_rotation_hz: float
    upsilon_t_x: float
    upsilon_r_x: float
    residual: float
    iterations: int
    speed: float
    rotation_hz: float
    speed_uncorrected: float
    rotation_hz_uncorrected: float

class CalibrationReport(_CalibrationRequired, total=False):
    """`heliswim calibrate --json`."""

    paper_upsilon_t_x: float
    paper_upsilon_r_x: float

class _HiRequired(TypedDict):
    upsilon_t_x: float
    upsilon_t_lateral: float
    upsilon_r_x: float
    phase_angle: float
    """φ (rad)."""
    phase_angle_over_pi: float
    fit_residual: float
    upsilon_t_y_max: float
    upsilon_t_z_max: float
    lateral_force_error_classic: float
    lateral_force_error_improved: float
    unknowns: int
    seconds: float
    source: str
    channel: Optional[ChannelSpec]
    convention: str
    memory_bytes: int

class HiReport(_HiRequired, total=False):
    """`heliswim hi --json`: eqs. (15)-(19)."""

    refined: Dict[str, Any]
    free_space: Dict[str, Any]
    ramps: List[Dict[str, Any]]
    joint: Dict[str, Any]

class _FlowRequired(TypedDict):
    source: str
    units: str
    phase: float
    tail_rotating: bool
    frame: str
    body_velocity: Vec
    body_angular_velocity: Vec
    tail_angular_velocity: Vec
    net_force: Vec
    points: Vec
    """(n, 3) swimmer frame."""
    velocity: Vec
    """(n, 3); NaN rows inside a part."""
    inside: List[Optional[str]]
    grid: Optional[Dict[str, Any]]
    unknowns: int
    seconds: float
    written: List[str]

class FlowReport(_FlowRequired, total=False):
    """`heliswim flow --json`, plus for a plane ``a``, ``b`` (1-D) and ``velocity_grid`` (nb, na, 3)."""

    a: Vec
    b: Vec
    velocity_grid: Vec

class CompareReport(TypedDict):
    """`heliswim compare --json`."""

    source: str
    periods: int
    duration: float
    hi: Dict[str, Any]
    runs: List[Dict[str, Any]]

class BrownianStatistics(TypedDict):
    """`heliswim.brownian_statistics(...)` (also part of a BrownianReport)."""

    lag: Vec
    """(n_lags,) lags τ (time units)."""
    msd: Vec
    """(n_lags,) ⟨|r(t+τ) − r(t)|²⟩ (length²)."""
    orientation_correlation: Vec
    """(n_lags,) ⟨e(t+τ)·e(t)⟩ of the swimmer axis."""
    translational_diffusion: Optional[float]
    """Long-lag MSD slope / 6 (length²/time)."""
    rotational_diffusion: Optional[float]
    """From ln C = a − 2 D_r τ (rad²/time)."""
    mean_speed: float
    """Along the axis (negative: body first)."""
    translational_fit_lags: Vec
    rotational_fit_lags: Vec
    long_time_reached: bool
    trajectories: int
    origins: int

class BrownianReport(BrownianStatistics):
    """`heliswim brownian --json`, plus the samples ``t`` (n_t,),
    ``position`` (N, n_t, 3) and ``quaternion`` (N, n_t, 4), lab frame,
    scalar first."""

    source: str
    units: str
    part: str
    model: str
    thermal: Dict[str, Any]
    duration: float
    dt: float
    steps_per_sample: int
    samples: int
    steps: int
    tumbles: int
    memory_bytes: int
    turned: bool
    prediction: Dict[str, Any]
    seconds: float
    steps_per_second: float
    threads: int
    notes: List[str]
    written: List[Optional[str]]
    near_wall: NotRequired[Dict[str, Any]]
    """Next to a wall: ``running``, ``escaped``, ``reached_wall``,
    ``pitch_range`` counts, ``escape_probability``, ``wall_probability``,
    ``residence_time``, ``time_to_wall`` (``{value, error}``), ``height``
    and ``pitch`` histograms (``{edges, fraction}``), ``radius_quantiles``,
    ``radius_convergence``, ``radii`` (the turning walkers' radii, sorted),
    ``fates``, ``end_times``."""
    t: Vec
    position: Vec
    quaternion: Vec

class StepOutCurve(TypedDict):
    """The curve of a StepOutReport: one entry per field frequency."""

    frequency: Vec
    """Field frequency (Hz in SI)."""
    speed: Vec
    """Mean lab velocity along the field's axis."""
    rotation_hz: Vec
    """Mean spin of the moment about the axis (Hz)."""
    synchronous: Vec
    """Whether the moment followed the field (bool array)."""
    wobble_angle: Vec
    """Mean angle between the swimmer's axis and the field's (degrees)."""
    periods: Vec
    """Field periods integrated."""

class StepOutReport(TypedDict):
    """`heliswim step-out --json`, the curve as arrays."""

    source: str
    conventions: Conventions
    step_out_frequency: float
    bracket_half_width: float
    estimate: float
    curve: StepOutCurve
    runs: int
    seconds: float

class SimulatorState(TypedDict):
    """A :class:`heliswim.Simulator`'s state (lab frame, config units)."""

    position: Vec
    """(3,) position of the body centre."""
    quaternion: Vec
    """(4,) orientation (w, x, y, z) of the swimmer frame: swimmer → lab."""
    velocity: Vec
    """(3,) deterministic velocity of the body centre at this state under the last command."""
    angular_velocity: Vec
    """(3,) deterministic body angular velocity (rad per time unit)."""
    phase: float
    """Tail phase relative to the body (rad, unwrapped)."""
    t: float
    """Time."""
    motor_rate: float
    """Tail rate relative to the body (rad per time unit)."""
    field_axis: Vec
    """(3,) the field's rotation axis now (lab; see the guide's control page)."""
    field_direction: Vec
    """(3,) the rotating field's in-plane direction now (lab, unit)."""
    ended: Optional[str]
    """Why the episode ended (a contact), or None."""

class SimulatorsState(TypedDict):
    """A :class:`heliswim.Simulators` batch's states: one row per swimmer."""

    position: Vec
    """(n, 3)."""
    quaternion: Vec
    """(n, 4), (w, x, y, z)."""
    velocity: Vec
    """(n, 3)."""
    angular_velocity: Vec
    """(n, 3)."""
    phase: Vec
    """(n,)."""
    t: Vec
    """(n,)."""
    motor_rate: Vec
    """(n,)."""
    field_axis: Vec
    """(n, 3)."""
    field_direction: Vec
    """(n, 3)."""
    done: "npt.NDArray[np.bool_]"
    """(n,) whether each swimmer's episode has ended."""
    ended: List[Optional[str]]
    """Why each episode ended, or None."""

FieldCommand = Mapping[str, Any]
"""A field for one step (lab frame): ``{"axis": (3,), "frequency": f}``
(rotating; optional ``"strength"`` (default the config's field.strength),
``"cone"`` (rad, default π/2)) or ``{"direction": (3,)}`` (static;
optional ``"strength"``). In a batch any entry may have one row per
swimmer."""

MotorCommand = Union[float, Mapping[str, Any]]
"""A motor rate f (float, turns per time unit, signed) or
``{"frequency": f}`` or ``{"torque": τ}`` (on the tail about +x)."""
