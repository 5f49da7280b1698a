"""Per-call cost of heliswim.Model.velocity against the vectorised numpy RFT
a user would write, side by side in one run.

The numpy version follows eq. (3) of Tabak & Yesilyurt (2014): 64-point
Gauss-Legendre along the tail's axial coordinate (arc-length element
|dP/ds|), Lighthill's coefficients (eqs. 5-6), the tail's 6x6 resistance
about the body centre, the body's 6x6 block, and the 6x6 force-free solve
with the tail's spin prescribed (lab- or body-frame actuation as the preset
says). Both produce [U, Omega] of the body at the same tail phase; their
agreement is printed too (the two quadratures differ: heliswim splits the
rule at the ramp's kink).

Run: python python/bench/velocity_vs_numpy.py [--preset NAME] [--json]
"""

import argparse
import json
import math
import platform
import time

import numpy as np

import heliswim as hs


def numpy_model(cfg):
    """A user's RFT: returns velocity(psi) -> (6,) using numpy only."""
    mu = cfg["fluid"]["viscosity"]
    body, tail, act = cfg["body"], cfg["tail"], cfg["actuation"]
    b0, lam, length, rt = tail["amplitude"], tail["wavelength"], tail["length"], tail["radius"]
    ramp = tail.get("ramp", 0.1)
    hand = -1.0 if tail.get("handedness", "left") == "left" else 1.0
    gap = tail.get("gap", rt)
    d = body["diameter"]
    dx = body.get("length", d)
    if body["shape"] != "sphere" or cfg.get("model", {}).get("dofs", "6") != "6":
        raise SystemExit("this benchmark's numpy model has a sphere body and 6 DOF only")
    x0 = 0.5 * dx + gap + rt
    k = 2.0 * math.pi / lam
    s, w = np.polynomial.legendre.leggauss(64)
    s = 0.5 * length * (s + 1.0)
    w = 0.5 * length * w
    sr = ramp * length
    amp = np.where(s < sr, b0 * s / max(sr, 1e-300), b0)
    damp = np.where(s < sr, b0 / max(sr, 1e-300), 0.0)
    # Arc length and alpha for Lighthill's coefficients (eqs. 5-6).
    speed0 = np.sqrt(1.0 + damp**2 + (hand * k * amp) ** 2)
    arc = float(np.sum(w * speed0))
    alpha = length / arc
    lg = math.log(0.18 * lam / (alpha * rt))
    ct = 2.0 * math.pi * mu / lg
    cn = 4.0 * math.pi * mu / (lg + 0.5)
    body_block = np.diag([3 * math.pi * mu * d] * 3 + [math.pi * mu * d**3] * 3)
    omega = 2.0 * math.pi * act["frequency"]
    lab = act.get("frame", "lab") == "lab"
    eye = np.eye(3)

    def velocity(psi):
        th = psi + hand * k * s
        c, sn = np.cos(th), np.sin(th)
        p = np.stack([x0 + s, amp * c, amp * sn], axis=1)
        dp = np.stack([np.ones_like(s), damp * c - amp * hand * k * sn, damp * sn + amp * hand * k * c], axis=1)
        sp = np.linalg.norm(dp, axis=1)
        t = dp / sp[:, None]
        a = cn * eye[None] + (ct - cn) * t[:, :, None] * t[:, None, :]
        a *= (w * sp)[:, None, None]
        sk = np.zeros((len(s), 3, 3))
        sk[:, 0, 1], sk[:, 0, 2] = -p[:, 2], p[:, 1]
        sk[:, 1, 0], sk[:, 1, 2] = p[:, 2], -p[:, 0]
        sk[:, 2, 0], sk[:, 2, 1] = -p[:, 1], p[:, 0]
        a_s = a @ sk
        bt = np.zeros((6, 6))
        bt[:3, :3] = a.sum(0)
        bt[:3, 3:] = -a_s.sum(0)
        bt[3:, :3] = -a_s.sum(0).T
        bt[3:, 3:] = -(sk @ a_s).sum(0)
        # Force-free: (Bb + Bt M) q = -Bt e omega, q = [U, Omega_b]; the
        # tail moves with U and Omega_t = Omega_b + omega_m e_x (body frame)
        # or with Omega_t,x = omega fixed (lab frame).
        m = np.eye(6)
        e = np.zeros(6)
        if lab:
            m[3, 3] = 0.0
        e[3] = 1.0
        lhs = body_block + bt @ m
        rhs = -(bt @ e) * omega
        return np.linalg.solve(lhs, rhs)

    return velocity


def batch(f, phases):
    """Seconds per call over one batch."""
    t0 = time.perf_counter()
    for psi in phases:
        f(psi)
    return (time.perf_counter() - t0) / len(phases)


def side_by_side(f_hs, f_np, rounds=9):
    """Median per-call times and median ratio over interleaved rounds (the
    two see the same machine state in each round)."""
    p_hs = [0.001 * i for i in range(20000)]
    p_np = [0.001 * i for i in range(500)]
    t_hs, t_np = [], []
    for _ in range(rounds):
        t_hs.append(batch(f_hs, p_hs))
        t_np.append(batch(f_np, p_np))
    ratios = [b / a for a, b in zip(t_hs, t_np)]
    return float(np.median(t_hs)), float(np.median(t_np)), float(np.median(ratios))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--preset", default="e-coli-minicell")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    cfg = hs.preset(args.preset)
    m = hs.Model(cfg)
    npv = numpy_model(cfg)
    a, b = m.velocity(0.7), npv(0.7)
    agreement = float(np.max(np.abs(a - b)) / np.max(np.abs(a)))
    t_hs, t_np, ratio = side_by_side(m.velocity, npv)
    out = {
        "preset": args.preset,
        "heliswim_us_per_call": t_hs * 1e6,
        "numpy_us_per_call": t_np * 1e6,
        "ratio": ratio,
        "max_relative_difference": agreement,
        "numpy": np.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "processor": platform.processor(),
    }
    if args.json:
        print(json.dumps(out))
    else:
        print(
            f"{args.preset}: heliswim.Model.velocity {t_hs * 1e6:.2f} us/call, "
            f"numpy RFT {t_np * 1e6:.1f} us/call: {ratio:.0f}x faster (median of 9 interleaved rounds) "
            f"(results agree to {agreement:.1e} relative)"
        )


if __name__ == "__main__":
    main()
