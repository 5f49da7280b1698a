"""heliswim quickstart: an E. coli minicell swimming by resistive force theory.

Run after `pip install ./python`:  python examples/python/quickstart.py
Units are the preset's (SI: m, s, Pa s); velocities in the swimmer frame
(x along the body axis, tail on +x), angular velocities in rad/s.
"""

import numpy as np

import heliswim as hs

cfg = hs.preset("e-coli-minicell")          # a dict with the TOML schema
print("tail amplitude:", cfg["tail"]["amplitude"], "m")

# Period averages (the same dict as `heliswim rft --json`).
avg = hs.rft(cfg)
u = avg["mean_velocity"][0]
print(f"mean speed {abs(u) * 1e6:.2f} µm/s (body-first: U_x < 0), "
      f"body rotation {avg['mean_body_rotation_hz']:.2f} Hz")

# A model built once, evaluated at any tail phase (rad).
model = hs.Model(cfg)
v = model.velocity(np.linspace(0, 2 * np.pi, 8, endpoint=False))   # (8, 6)
print("U_x over the period (µm/s):", np.round(v[:, 0] * 1e6, 3))

# A trajectory: a dict of numpy columns named like the CSV's.
tr = hs.trajectory(cfg, periods=3, samples_per_period=32)
print(f"after {tr['t'][-1]:.3f} s the body centre is at x = {tr['x'][-1] * 1e6:.3f} µm")

# Change the design and sweep it.
res = hs.sweep(cfg, vary={"tail.amplitude": [0.1e-6, 0.15e-6, 0.2e-6]})
for b, ux in zip(res["tail.amplitude"], res["mean_velocity_x"]):
    print(f"B0 = {b * 1e6:.2f} µm → speed {abs(ux) * 1e6:.2f} µm/s")

# Bad input raises ConfigError naming the field.
cfg["tail"]["radius"] = -1.0
try:
    hs.rft(cfg)
except hs.ConfigError as e:
    print("ConfigError:", e)
