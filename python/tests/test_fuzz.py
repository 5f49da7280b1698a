"""Python dict inputs, fuzzed: preset dicts with values of every kind put at
random keys (None, NaN, huge ints, strings, lists, nested and
self-referencing dicts, numpy arrays and scalars, bytes, objects). Each call
returns a finite report or raises a HeliswimError subclass, never another
exception, never a crash. CI runs a bounded slice (HELISWIM_FUZZ_CASES,
default 300, seed HELISWIM_FUZZ_SEED, default 20261218)."""

import math
import os
import random

import numpy as np

import heliswim as hs


def values(rng, d):
    return [
        None,
        math.nan,
        math.inf,
        -math.inf,
        0.0,
        -0.0,
        1e308,
        -1,
        2**70,
        True,
        "left",
        "",
        "x" * 1000,
        [],
        [1.0, 2.0],
        [[0.0, 0.0]] * 3,
        {"a": 1},
        d,  # the dict itself: a cycle
        np.float32(0.5),
        np.int64(7),
        np.array([1.0, 1.0, 1.0]),
        np.zeros((2, 2)),
        b"bytes",
        object(),
        rng.uniform(-1e3, 1e3),
        10.0 ** rng.randint(-30, 30),
    ]


def mutate(rng, d):
    for _ in range(rng.randint(1, 3)):
        keys = [(t, k) for t, sub in d.items() if isinstance(sub, dict) for k in sub]
        choice = rng.random()
        if choice < 0.6 and keys:
            t, k = rng.choice(keys)
            d[t][k] = rng.choice(values(rng, d))
        elif choice < 0.75 and keys:
            t, k = rng.choice(keys)
            d[t].pop(k, None)
        elif choice < 0.9:
            t = rng.choice(list(d))
            d[t] = rng.choice(values(rng, d))
        else:
            d[rng.choice(["tial", "extra", "model"])] = rng.choice(values(rng, d))
    return d


def test_fuzzed_dicts_raise_heliswim_errors_only():
    cases = int(os.environ.get("HELISWIM_FUZZ_CASES", "300"))
    seed = int(os.environ.get("HELISWIM_FUZZ_SEED", "20261218"))
    rng = random.Random(seed)
    names = [n for n in hs.presets() if not n.startswith("robot")]  # capsules cost a solve
    ok = refused = 0
    for _ in range(cases):
        d = mutate(rng, hs.preset(rng.choice(names)))
        try:
            r = hs.rft(d, phases=8)
        except hs.HeliswimError as e:
            assert str(e), "an empty message"
            refused += 1
            continue
        assert np.all(np.isfinite(r["mean_velocity"]))
        ok += 1
    print(f"python fuzz: {cases} cases (seed {seed}), {ok} solved, {refused} refused")
    assert ok > 0 and refused > 0
