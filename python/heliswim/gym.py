"""Gymnasium environments: steer a magnetic helical swimmer to a target.

``import heliswim.gym`` registers (needs ``pip install "heliswim[gym]"``):

* ``heliswim/ReachTarget-v0``: reach a target point in 3-D, in free space,
  under gravity and thermal noise.
* ``heliswim/ReachTargetTube-v0``: reach a target along the axis of a tube
  without touching its wall.

The swimmer is a config with a ``[magnet]`` and a rotating ``[field]``
(default: the ``magnetic-helix`` preset, dimensionless: lengths in body
diameters D, times in the field periods of f = 1); every step advances a
:class:`heliswim.Simulator` (RFT by default) by ``dt`` under the action's
field.

**Action** (``Box(-1, 1, (4,))``): ``a[:3]`` the field's rotation axis (lab
frame; normalised; a zero vector keeps the last axis), ``a[3]`` its
frequency ``f = (a[3] + 1)/2 · frequency_max`` (strength: the config's).

**Observation** (``Box(-inf, inf, (7,))``, float64): the target relative to
the body centre in units of ``scale`` (the swimmer's length: body plus
tail, lab frame), then the orientation quaternion (w, x, y, z).

**Reward**: the progress toward the target over the step, in ``scale``
units, minus ``time_penalty`` per step; ``+1`` on arrival, ``−1`` when the
episode ends on a contact (the tube's wall, or a wall table's range).

**Termination**: arrival within ``tolerance`` (× ``scale``) of the target,
or a contact. **Truncation**: ``max_episode_steps`` (the registration's;
200).

The tube of ``ReachTargetTube-v0`` bounds the task, not the flow: RFT has
no walls, so the swimmer swims as in free space and touching the wall
(its centre farther than ``radius − clearance`` from the axis) ends the
episode. The hydrodynamics of a tube or a wall needs a boundary-integral
model: give ``model="wall-table"`` with a config whose ``model.table`` is a
wall table (``heliswim wall-table build``) for a swimmer above a wall.
"""

import math

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError:  # pragma: no cover - the message is the point
    raise ImportError('heliswim.gym needs gymnasium: pip install "heliswim[gym]"') from None

import heliswim as _hs

__all__ = ["ReachTarget", "ReachTargetTube"]


_STEP_OUT: "dict[str, float]" = {}


def _step_out(cfg, model):
    """The step-out frequency of a config under ``model`` (``"rft"``,
    ``"improved-rft"`` or ``"bem"``), computed once per process, config and
    model (a bisection of a few seconds; keyed by the config's TOML). Of the
    noise-free swimmer: ``heliswim.step_out`` does not use a
    ``[thermal]``, so one is left out of the key (and the call)."""
    cfg = {k: v for k, v in cfg.items() if k != "thermal"}
    key = (_hs.dumps(cfg), model)
    if key not in _STEP_OUT:
        _STEP_OUT[key] = _hs.step_out(cfg, model=model, points=4)["step_out_frequency"]
    return _STEP_OUT[key]


def _step_out_of(cfg, model):
    """The config and model whose step-out frequency bounds the action: the
    environment's own model (``model``, or the config's ``model.kind``); for
    a wall table, RFT's in free space (``heliswim.step_out`` integrates 60
    field periods, which a heavy swimmer would spend sinking onto the wall:
    give ``frequency_max`` for a bound at the wall)."""
    table = (cfg.get("model") or {}).get("kind") == "wall-table"
    kind = model if model is not None else (cfg.get("model") or {}).get("kind", "rft")
    if table or kind == "wall-table":
        cfg = {k: v for k, v in cfg.items() if k != "wall"}
        cfg["model"] = {k: v for k, v in (cfg.get("model") or {}).items() if k not in ("kind", "table")}
    return cfg, kind if kind in ("rft", "improved-rft", "bem") else "rft"


def _length(cfg):
    """Swimmer length (body plus tail, config units)."""
    body = cfg["body"]
    length = body.get("length", body.get("diameter", 1.0)) or 1.0
    tail = cfg.get("tail") or {}
    return float(length + tail.get("length", 0.0))


class ReachTarget(gymnasium.Env):
    """Reach a target point with a magnetic helical swimmer (see the module
    docstring for the spaces, reward and termination).

    ``cfg``: a preset name or config dict with a ``[magnet]`` and a
    rotating ``[field]``; ``kT``: thermal energy in the config's units (a
    ``[thermal]`` added; 0: none; None: the config's own); ``distance``:
    the target's distance from the start (× ``scale``), in a uniformly
    random direction; ``frequency_max``: default 0.9 × the swimmer's step-out
    frequency under the environment's model (``heliswim.step_out``; RFT's
    for a wall table) so that a full action stays synchronous."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        cfg="magnetic-helix",
        model=None,
        dt=2.0,
        distance=1.0,
        tolerance=0.3,
        frequency_max=None,
        kT=1e-3,
        time_penalty=0.01,
        rtol=1e-6,
        render_mode=None,
    ):
        cfg = _hs.preset(cfg) if isinstance(cfg, str) else dict(cfg)
        if "magnet" not in cfg or (cfg.get("field") or {}).get("kind") != "rotating":
            raise _hs.ConfigError(
                "invalid input `cfg`: the environment steers a magnetic swimmer: give a config with [magnet] and a rotating [field]"
            )
        if kT is not None:
            cfg = {k: v for k, v in cfg.items() if k != "thermal"}
            if kT > 0:
                cfg["thermal"] = {"kT": float(kT)}
        for name, v in (("dt", dt), ("distance", distance), ("tolerance", tolerance)):
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise _hs.ConfigError(f"invalid input `{name}`: must be a finite number > 0 (got {v!r})")
        self.cfg = cfg
        self.scale = _length(cfg)
        self.dt = float(dt)
        self.distance = float(distance)
        self.tolerance = float(tolerance)
        self.time_penalty = float(time_penalty)
        if frequency_max is None:
            frequency_max = 0.9 * _step_out(*_step_out_of(cfg, model))
        self.frequency_max = float(frequency_max)
        self.strength = float(cfg["field"]["strength"])
        self._sim = _hs.Simulator(cfg, model=model, rtol=rtol, atol=rtol * 1e-3)
        self.render_mode = render_mode
        self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(7,), dtype=np.float64)
        self.target = np.zeros(3)
        self._axis = np.array(cfg["field"].get("axis", [1.0, 0.0, 0.0]), dtype=float)

    # Where an episode starts and its target: overridden by the variants.
    def _start_and_target(self):
        u = self.np_random.normal(size=3)
        return np.zeros(3), u / np.linalg.norm(u) * self.distance * self.scale

    def _contact(self, state):
        """A reason the task's own boundary ends the episode, or None."""
        return None

    def _observe(self, state):
        rel = (self.target - state["position"]) / self.scale
        return np.concatenate([rel, state["quaternion"]]).astype(np.float64)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        start, self.target = self._start_and_target()
        # The swimmer's noise from the environment's generator: reproducible
        # by the reset's seed.
        noise_seed = int(self.np_random.integers(0, 2**63 - 1))
        state = self._sim.reset(seed=noise_seed, state={"position": start})
        self._axis = np.array(self.cfg["field"].get("axis", [1.0, 0.0, 0.0]), dtype=float)
        self._distance = float(np.linalg.norm(self.target - state["position"]))
        return self._observe(state), {"distance": self._distance / self.scale}

    def field(self, action):
        """The field command of an action (a dict for ``Simulator.step``)."""
        a = np.asarray(action, dtype=float)
        if a.shape != (4,) or not np.all(np.isfinite(a)):
            raise _hs.ConfigError(f"invalid input `action`: expected 4 finite numbers (got {a!r})")
        a = np.clip(a, -1.0, 1.0)
        n = np.linalg.norm(a[:3])
        if n > 1e-9:
            self._axis = a[:3] / n
        f = 0.5 * (a[3] + 1.0) * self.frequency_max
        return {"axis": self._axis, "frequency": f, "strength": self.strength}

    def step(self, action):
        state = self._sim.step(self.dt, field=self.field(action))
        d = float(np.linalg.norm(self.target - state["position"]))
        reward = (self._distance - d) / self.scale - self.time_penalty
        self._distance = d
        reason = state["ended"] or self._contact(state)
        arrived = d <= self.tolerance * self.scale
        if arrived:
            reward += 1.0
        elif reason is not None:
            reward -= 1.0
        info = {"distance": d / self.scale, "t": state["t"]}
        if reason is not None:
            info["ended"] = reason
        return self._observe(state), float(reward), bool(arrived or reason is not None), False, info


class ReachTargetTube(ReachTarget):
    """Reach a target on the axis of a tube (along lab x, through the start)
    without touching its wall: ``radius`` and the target's ``distance`` in
    units of ``scale``; the swimmer starts on the axis, aligned with it, and
    the target is ahead of it or behind it at random. The tube bounds the task, not the flow (see the module
    docstring)."""

    def __init__(self, cfg="magnetic-helix", radius=0.5, distance=2.0, **kwargs):
        super().__init__(cfg, distance=distance, **kwargs)
        if not (isinstance(radius, (int, float)) and math.isfinite(radius) and radius > 0):
            raise _hs.ConfigError(f"invalid input `radius`: must be a finite number > 0 (got {radius!r})")
        self.radius = float(radius)
        # The body's half-width keeps the centre this far inside the wall.
        self.clearance = 0.5 * float(self.cfg["body"].get("diameter", 0.0) or 0.0) / self.scale

    def _start_and_target(self):
        sign = 1.0 if self.np_random.random() < 0.5 else -1.0
        return np.zeros(3), np.array([sign * self.distance * self.scale, 0.0, 0.0])

    def _contact(self, state):
        r = math.hypot(state["position"][1], state["position"][2]) / self.scale
        if r > self.radius - self.clearance:
            return f"touched the tube's wall (centre {r:.3f} from the axis, radius {self.radius})"
        return None


gymnasium.register(
    id="heliswim/ReachTarget-v0",
    entry_point="heliswim.gym:ReachTarget",
    max_episode_steps=200,
)
gymnasium.register(
    id="heliswim/ReachTargetTube-v0",
    entry_point="heliswim.gym:ReachTargetTube",
    max_episode_steps=200,
)
