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
    sweep,
    trajectory,
)

__all__ = [
    "ConfigError",
    "Model",
    "__version__",
    "bem",
    "calibrate",
    "compare",
    "dumps",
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
