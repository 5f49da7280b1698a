"""heliswim.gym: every registered environment passes Gymnasium's checker, is
reproducible by its seed and runs vectorised."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
import heliswim as hs  # noqa: E402
import heliswim.gym  # noqa: E402,F401
from gymnasium.utils.env_checker import check_env  # noqa: E402

IDS = sorted(k for k in gymnasium.registry if k.startswith("heliswim/"))


def test_the_environments_are_registered():
    assert IDS == ["heliswim/ReachTarget-v0", "heliswim/ReachTargetTube-v0"]


@pytest.mark.filterwarnings("ignore:.*infinity.*")
@pytest.mark.parametrize("env_id", IDS)
def test_check_env(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)


def test_the_frequency_bound_is_the_models_own_step_out(monkeypatch):
    """The default ``frequency_max`` is 0.9 × the step-out frequency of the
    environment's own model: under ``model="bem"`` the boundary integral's
    (0.316 f for the preset, RFT's 0.320 f; each model's step-out is tested
    in the Rust suite), asked of ``_step_out`` with that model (recorded
    here instead of computed, so no bisection runs)."""
    asked = []

    def step_out(cfg, model):
        asked.append(model)
        return {"bem": 0.316, "rft": 0.320}[model]

    monkeypatch.setattr(heliswim.gym, "_step_out", step_out)
    for model, bound in (("bem", 0.316), (None, 0.320)):
        env = heliswim.gym.ReachTarget(model=model, kT=1e-3)
        assert env.frequency_max == pytest.approx(0.9 * bound, rel=1e-15)
    assert asked == ["bem", "rft"]


def test_a_wall_tables_frequency_bound_is_computed_in_free_space():
    """With a wall table the step-out frequency that bounds the action is
    RFT's in free space: the wall and the table are left out of the config
    it is computed from (60 field periods at the wall would sink a heavy
    swimmer onto it), the environment's other models keep theirs."""
    cfg = hs.preset("magnetic-helix")
    cfg["wall"] = {"normal": [0.0, 0.0, 1.0], "distance": 3.0}
    cfg["model"] = {"kind": "wall-table", "table": "t.npz", "dofs": "6"}
    for model in (None, "wall-table"):
        free, m = heliswim.gym._step_out_of(cfg, model)
        assert m == "rft" and "wall" not in free and free["model"] == {"dofs": "6"}
    free, m = heliswim.gym._step_out_of(cfg, "bem")
    assert m == "bem" and "wall" not in free
    plain = hs.preset("magnetic-helix")
    assert heliswim.gym._step_out_of(plain, None) == (plain, "rft")
    assert "wall" in cfg and cfg["model"]["kind"] == "wall-table"  # not modified


def _rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.append(obs, r))
        if term or trunc:
            break
    return out


@pytest.mark.parametrize("env_id", IDS)
def test_a_seed_is_a_run(env_id):
    env = gymnasium.make(env_id)
    actions = np.random.default_rng(0).uniform(-1, 1, size=(8, 4)).astype(np.float32)
    a, b, c = _rollout(env, 5, actions), _rollout(env, 5, actions), _rollout(env, 6, actions)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not np.array_equal(a[0], c[0]) or not np.array_equal(a[-1], c[-1])


def test_vector_environments():
    v = gymnasium.make_vec("heliswim/ReachTarget-v0", num_envs=3, vectorization_mode="sync")
    obs, _ = v.reset(seed=2)
    assert obs.shape == (3, 7)
    obs, r, term, trunc, _ = v.step(v.action_space.sample())
    assert obs.shape == (3, 7) and r.shape == (3,) and np.all(np.isfinite(r))
    # Each copy has its own target (the seeds 2, 3, 4).
    assert len({tuple(np.round(o[:3], 9)) for o in obs}) == 3


def test_swimming_toward_the_target_is_rewarded():
    # The helix is left-handed: it swims against its field's axis, so the
    # axis pointed away from the target brings it closer once it has turned
    # to the new axis (~15 steps of 2 time units, at half the top frequency), and the axis toward the
    # target drives it away.
    env = gymnasium.make("heliswim/ReachTarget-v0", kT=0.0).unwrapped
    obs, _ = env.reset(seed=0)
    away = -obs[:3] / np.linalg.norm(obs[:3])
    # Half the top frequency (a[3] = 0); measured +0.0034 and −0.028 per
    # step over steps 20–40 (the time penalty is 0.01).
    gains = [env.step(np.concatenate([away, [0.0]]))[1] for _ in range(40)]
    assert np.mean(gains[20:]) > 0, gains
    obs, _ = env.reset(seed=0)
    wrong = np.concatenate([-away, [0.0]])
    assert np.mean([env.step(wrong)[1] for _ in range(40)][20:]) < -0.01


def test_bad_input_raises_config_error():
    env = gymnasium.make("heliswim/ReachTarget-v0").unwrapped
    env.reset(seed=0)
    with pytest.raises(hs.ConfigError, match="`action`"):
        env.step(np.array([np.nan, 0, 0, 0]))
    with pytest.raises(hs.ConfigError, match="`action`"):
        env.step(np.zeros(3))
    with pytest.raises(hs.ConfigError, match="`cfg`"):
        gymnasium.make("heliswim/ReachTarget-v0", cfg="base-case")
    with pytest.raises(hs.ConfigError, match="`dt`"):
        gymnasium.make("heliswim/ReachTarget-v0", dt=-1.0)
